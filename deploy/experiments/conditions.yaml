# The shipped study across conditions (issue 15): ./cohelm experiment --conditions deploy/experiments/conditions.yaml
# 2 scenarios x 3 cross currents x 2 along currents x 2 velocity sensors x 2 starts = 48
# conditions, each the paper's crossover with 16 simulated participants (1536 trials).
# current_along_m_s -0.1: head-on along the first leg (u_path: following on the last).
# Format: README.md here.
description: "u_path and s_curve x cross current {0, 0.05, 0.1} m/s x along current {0, -0.1 (head-on)} m/s x velocity sensor {none, dvl} x start {on the tape, 0.2 m beside}"
participants: 16
seed: 1
factors:
  scenario: [u_path, s_curve]
  current_cross_m_s: [0.0, 0.05, 0.1]
  current_along_m_s: [0.0, -0.1]
  velocity_sensor: [none, dvl]
  start_offset_m: [0.0, 0.2]
fixed:
  # Control sees the true errors (the ideal sensor): with vision in the loop each trial
  # renders and processes ~1500 frames (about 15 s of a loaded 2-core machine per trial,
  # some 3 hours for this grid). Set true to study vision too (vision_noise_sigma).
  vision_in_loop: false
