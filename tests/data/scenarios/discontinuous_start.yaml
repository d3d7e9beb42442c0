# Broken on purpose (tests/unit/scenario): the explicit start of segment 2 is 5 cm off the chain.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 0.6, heading_deg: 0}
  segments:
    - {type: line, length_m: 1.0}
    - type: arc
      radius_m: 0.8
      angle_deg: 90
      turn: left
      start: {x_m: 1.5, y_m: 0.6, heading_deg: 0}
    - type: line
      length_m: 0.5
      start: {x_m: 2.35, y_m: 1.4, heading_deg: 90}
