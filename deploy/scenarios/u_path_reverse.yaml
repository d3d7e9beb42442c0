# The paper's U-shaped path driven backwards (issue 15, V < 0): the same path, gaps, tags
# and targets (u_path.yaml); the vehicle starts at the path's end heading along it (+x) and
# backs toward the start (goal s 0.1 m). Tag sides, curvatures and s are the path's
# (increasing s); mission/path gives vision each tag's curvature in the direction of travel
# (the segment before it). Format: README.md in this directory.
name: u_path_reverse
description: "u_path reversed: from the end back to the start, heading along the path"
direction: reverse
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
colours:
  tape_bgr: [40, 40, 210]
  background_bgr: [225, 205, 180]
  wall_bgr: [70, 60, 50]
  target_bgr: [35, 35, 35]
path:
  start: {x_m: 4.9, y_m: 0.55, heading_deg: 180}
  segments:
    - {type: line, length_m: 3.4}
    - type: arc
      radius_m: 0.7
      angle_deg: 90
      turn: right
      start: {x_m: 1.5, y_m: 0.55, heading_deg: 180}
    - type: line
      length_m: 0.3
      start: {x_m: 0.8, y_m: 1.25, heading_deg: 90}
    - type: arc
      radius_m: 0.7
      angle_deg: 90
      turn: right
      start: {x_m: 0.8, y_m: 1.55, heading_deg: 90}
    - type: line
      length_m: 3.4
      start: {x_m: 1.5, y_m: 2.25, heading_deg: 0}
gaps:
  - {label: A, s_start_m: 1.6, s_end_m: 1.9}    # first straight
  - {label: B, s_start_m: 4.55, s_end_m: 4.85}  # between the curves, into the second
  - {label: C, s_start_m: 7.2, s_end_m: 7.5}    # last straight
# On the outside of the curves (the vehicle's left), face down. Curve joints are at
# s = 3.4, 3.4 + 0.35 pi = 4.4996, 4.7996 and 5.8991.
tags:
  - {id: 0, s_m: 3.4, side: left, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: -1.428571}
  - {id: 1, s_m: 4.4996, side: left, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: 0.0}
  - {id: 2, s_m: 4.7996, side: left, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: -1.428571}
  - {id: 3, s_m: 5.8991, side: left, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: 0.0}
targets:
  - {id: 1, s_m: 0.7, side: left, offset_m: 0.35, radius_m: 0.06, slits: 3}
  - {id: 2, s_m: 1.2, side: right, offset_m: 0.4, radius_m: 0.06, slits: 5}
  - {id: 3, s_m: 2.6, side: left, offset_m: 0.35, radius_m: 0.06, slits: 2}
  - {id: 4, s_m: 3.95, side: left, offset_m: 0.4, radius_m: 0.06, slits: 4}
  - {id: 5, s_m: 5.35, side: right, offset_m: 0.35, radius_m: 0.06, slits: 6}
  - {id: 6, s_m: 6.5, side: right, offset_m: 0.4, radius_m: 0.06, slits: 2}
  - {id: 7, s_m: 7.9, side: left, offset_m: 0.3, radius_m: 0.06, slits: 5}
  - {id: 8, s_m: 8.6, side: right, offset_m: 0.4, radius_m: 0.06, slits: 3}
vehicle_start: {x_m: 4.9, y_m: 2.25, heading_deg: 0}
goal_s_m: 0.1
