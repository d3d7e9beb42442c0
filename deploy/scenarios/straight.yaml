# One straight across the pool with one gap: the simplest path, for tests and tuning.
# Format: README.md in this directory.
name: straight
description: "4.4 m straight along +x, one gap, one tag at the start"
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.4}
gaps:
  - {label: A, s_start_m: 2.0, s_end_m: 2.3}
tags:
  - {id: 10, s_m: 0.3, side: left, offset_m: 0.25, size_m: 0.1}
targets:
  - {id: 1, s_m: 1.2, side: left, offset_m: 0.4, radius_m: 0.06, slits: 3}
  - {id: 2, s_m: 3.0, side: right, offset_m: 0.4, radius_m: 0.06, slits: 4}
goal_s_m: 4.3
