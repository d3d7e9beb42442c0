# trial configuration
# Every key with its default; each comment gives range, unit and meaning.
experiment:
  participants: 16  # [1, 1000] 1; simulated participants (each does MC and CC)
  seed: 1  # [0, 9223372036854775807] 1; master seed of the population and of every trial
  scenario: "u_path"  # any text; scenario name (deploy/scenarios/<name>.yaml) or file
  threads: 2  # [1, 64] 1; trials computed in parallel
  vision_in_loop: true  # true or false; render every frame and run vision on it (false: control sees the true errors)
  time_limit_s: 120  # [1, 3600] s; a trial not at the goal by then ends
  series_rate_hz: 20  # [1, 100] Hz; time-series rows per second
  jpeg: false  # true or false; encode and decode every frame as JPEG in the lockstep loop, as the live system does (slower)
  # issue 15: the simulated population, for studies across conditions
  population:
    skill_lo: 0  # [0, 1] 1; participants' skill is drawn uniformly from [skill_lo, skill_hi] (perception noise, anticipation)
    skill_hi: 1  # [0, 1] 1; upper end of the skill draw
    reaction_delay_median_s: 0.25  # [0.05, 1] s; median of the log-normal reaction-delay draw
    reaction_delay_lo_s: 0.15  # [0, 1.5] s; shortest reaction delay drawn
    reaction_delay_hi_s: 0.5  # [0.05, 1.5] s; longest reaction delay drawn
services:
  control_config: ""  # any text; control config the study uses (empty: deploy/config/control.yaml, what the live service reads)
  vehicle_io_config: ""  # any text; vehicle_io config the study uses (empty: deploy/config/vehicle_io.yaml)
  haptic_console_config: ""  # any text; haptic_console config the study uses: stick, haptics, maps, operator base (empty: deploy/config/haptic_console.yaml)
metrics:
  min_episode_s: 0.3  # [0, 10] s; shortest path-lost episode counted (vision invalid outside a gap)
live:
  time_limit_s: 120  # [1, 3600] s; a live trial not at the goal by then is aborted
  settle_s: 1  # [0, 10] s; wait after TRIAL_START before measuring (vehicle reset)
  start_timeout_s: 30  # [1, 600] s; how long to wait for sim/truth and mission/path before giving up
dds:
  command_deadline_s: 0.1  # [0.005, 10] s; deadline of the command profile: a reader reports deadline missed when no sample came within it
  command_lease_s: 0.5  # [0.05, 30] s; liveliness lease of the command profile: a killed writer is declared not alive after it
  reliable_max_blocking_s: 0.05  # [0.001, 1] s; longest a reliable write may block on a full history
  ros2_names: false  # true or false; also publish every topic as rt/cohelm/<name> with type cohelm::msg::dds_::<Type>_ (ROS 2 names)
topics:
  camera_image: "camera/image"  # any text; DDS topic name
  camera_feedback: "camera/feedback"  # any text; DDS topic name
  camera_status: "camera/status"  # any text; DDS topic name
  vehicle_state: "vehicle/state"  # any text; DDS topic name
  vision_path: "vision/path"  # any text; DDS topic name
  operator_input: "operator/input"  # any text; DDS topic name
  control_command: "control/command"  # any text; DDS topic name
  control_guidance: "control/guidance"  # any text; DDS topic name
  control_status: "control/status"  # any text; DDS topic name
  sim_truth: "sim/truth"  # any text; DDS topic name
  mission_path: "mission/path"  # any text; DDS topic name
  trial_event: "trial/event"  # any text; DDS topic name
