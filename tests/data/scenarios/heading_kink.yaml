# Broken on purpose (tests/unit/scenario): the explicit start of segment 1 has a heading kink.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 1.0}
    - type: line
      length_m: 1.0
      start: {x_m: 1.5, y_m: 1.35, heading_deg: 10}
