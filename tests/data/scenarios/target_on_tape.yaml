# Broken on purpose (tests/unit/scenario): a target lying on the tape.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
targets:
  - {id: 1, s_m: 1.0, side: left, offset_m: 0.05, radius_m: 0.06, slits: 2}
