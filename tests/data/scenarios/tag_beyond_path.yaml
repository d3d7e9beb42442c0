# Broken on purpose (tests/unit/scenario): a tag at s = 4.5 m on a 4 m path.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
tags:
  - {id: 1, s_m: 0.5, side: left, offset_m: 0.25, size_m: 0.1}
  - {id: 2, s_m: 4.5, side: left, offset_m: 0.25, size_m: 0.1}
