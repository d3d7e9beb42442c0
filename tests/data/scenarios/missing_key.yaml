# Broken on purpose (tests/unit/scenario): the required key tape_width_m is missing.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
