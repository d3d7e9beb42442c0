# Broken on purpose (tests/unit/scenario): target id 3 appears twice.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
targets:
  - {id: 3, s_m: 1.0, side: left, offset_m: 0.4, radius_m: 0.06, slits: 2}
  - {id: 3, s_m: 2.0, side: right, offset_m: 0.4, radius_m: 0.06, slits: 4}
