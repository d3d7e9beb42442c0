# s_curve driven backwards (issue 15, V < 0): the same path, tags and targets, the vehicle
# starts at the path's end heading along it (+x) and backs toward the start (goal s 0.1 m).
# Tag sides, curvatures and s are the path's (increasing s); mission/path gives vision each
# tag's curvature in the direction of travel (the segment before it). Format: README.md.
name: s_curve_reverse
description: "s_curve reversed: from the end back to the start, heading along the path"
direction: reverse
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 0.6, heading_deg: 0}
  segments:
    - {type: line, length_m: 1.0}
    - {type: arc, radius_m: 0.8, angle_deg: 90, turn: left}
    - type: arc
      radius_m: 0.8
      angle_deg: 90
      turn: right
      start: {x_m: 2.3, y_m: 1.4, heading_deg: 90}
    - type: line
      length_m: 1.0
      start: {x_m: 3.1, y_m: 2.2, heading_deg: 0}
gaps:
  - {label: A, s_start_m: 3.9, s_end_m: 4.1}
# Curve joints at s = 1.0, 1.0 + 0.4 pi = 2.2566 and 3.5133.
tags:
  - {id: 20, s_m: 1.0, side: right, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: 1.25}
  - {id: 21, s_m: 2.2566, side: right, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: -1.25}
  - {id: 22, s_m: 3.5133, side: left, offset_m: 0.25, size_m: 0.1, curvature_after_1_m: 0.0}
targets:
  - {id: 1, s_m: 0.5, side: left, offset_m: 0.4, radius_m: 0.06, slits: 2}
  - {id: 2, s_m: 4.2, side: right, offset_m: 0.4, radius_m: 0.06, slits: 5}
vehicle_start: {x_m: 4.1, y_m: 2.2, heading_deg: 0}
goal_s_m: 0.1
