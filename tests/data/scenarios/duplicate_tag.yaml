# Broken on purpose (tests/unit/scenario): tag id 7 appears twice.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
tags:
  - {id: 7, s_m: 0.5, side: left, offset_m: 0.25, size_m: 0.1}
  - {id: 8, s_m: 1.5, side: left, offset_m: 0.25, size_m: 0.1}
  - {id: 7, s_m: 2.5, side: right, offset_m: 0.25, size_m: 0.1}
