# camera_source configuration
# Every key with its default; each comment gives range, unit and meaning.
stream:
  host: "0.0.0.0"  # any text; IPv4 address to bind the stream's UDP port on (0.0.0.0: every interface)
  port: 5600  # [1, 65535] 1; UDP port of the H.264 RTP stream (BlueOS: 5600 + camera index)
  payload_type: 96  # [96, 127] 1; RTP payload type of the stream (BlueOS: 96)
  jitter_latency_ms: 50  # [0, 2000] ms; rtpjitterbuffer latency of the decoder (reordering window)
  receive_buffer_kb: 4096  # [64, 65536] KiB; UDP receive buffer asked for (the kernel caps it at net.core.rmem_max)
  timeout_s: 2  # [0.2, 60] s; no packet for this long: NO_STREAM (before the first frame) or STOPPED
  frame_timeout_s: 1  # [0.1, 60] s; streaming, packets arrive, no frame decoded for this long: WAITING_KEYFRAME
  decode_timeout_s: 3  # [0.5, 60] s; a whole keyframe (SPS, PPS, IDR) arrived this long ago and nothing was decoded: restart the decoder
  restart_backoff_s: 1  # [0.1, 60] s; at least this long between decoder starts
camera:
  calibration: "bluerov2_lowlight"  # any text; calibration file: a name in deploy/camera/ (bluerov2_lowlight, ardusub_sim) or a path
  jpeg_quality: 85  # [1, 100] 1; JPEG quality of camera/image
  max_rate_hz: 30  # [1, 120] Hz; camera/image at most this often (extra frames dropped)
rates:
  status_period_s: 1  # [0.1, 60] s; camera/status period (plus one at every change)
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
