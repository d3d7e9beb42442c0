# Broken on purpose (tests/unit/scenario): the stated curvature_after contradicts the path.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 0.6, heading_deg: 0}
  segments:
    - {type: line, length_m: 1.0}
    - {type: arc, radius_m: 0.8, angle_deg: 90, turn: left}
tags:
  - {id: 1, s_m: 1.0, side: right, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: -1.25}
