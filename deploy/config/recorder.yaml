# recorder configuration
# Every key with its default; each comment gives range, unit and meaning.
record:
  output_dir: "runs/recordings"  # any text; parent folder of recordings made without --out
  flush_period_s: 0.5  # [0.05, 1] s; files are flushed at least this often, so a crash loses at most this much
  fsync: false  # true or false; also fdatasync on every flush, so a power loss loses at most a period
  camera_every_n: 1  # [0, 1000] 1; keep every n-th camera frame as a file (0: none, 1: all); every frame's metadata is kept
  mcap: true  # true or false; also write recording.mcap: every sample as received (CDR), one chunk per flush, for Foxglove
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
