# Broken on purpose (tests/unit/scenario): gap B ends beyond the 4 m path.
name: broken
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
gaps:
  - {label: A, s_start_m: 1.0, s_end_m: 1.3}
  - {label: B, s_start_m: 3.8, s_end_m: 4.2}
