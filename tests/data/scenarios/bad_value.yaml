# Broken on purpose (tests/unit/scenario): an arc radius out of range (negative).
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 2.0}
    - {type: arc, radius_m: -0.5, angle_deg: 90, turn: left}
