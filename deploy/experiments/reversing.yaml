# Reversing across conditions (issue 15): ./cohelm experiment --conditions deploy/experiments/reversing.yaml
# The two reversed scenarios (V < 0: from the path's end back to its start) x cross current
# {0, 0.05, 0.1} m/s x velocity sensor {none, dvl} = 12 conditions, each the paper's
# crossover with 16 simulated participants (384 trials). The current is to the left of the
# scenario's start direction (the reversed vehicle's heading: it backs against it).
# Format: README.md here.
description: "s_curve_reverse and u_path_reverse x cross current {0, 0.05, 0.1} m/s x velocity sensor {none, dvl}"
participants: 16
seed: 1
factors:
  scenario: [s_curve_reverse, u_path_reverse]
  current_cross_m_s: [0.0, 0.05, 0.1]
  velocity_sensor: [none, dvl]
fixed:
  vision_in_loop: false  # as conditions.yaml: control sees the true errors
