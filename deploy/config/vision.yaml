# vision configuration
# Every key with its default; each comment gives range, unit and meaning.
# tape.colour.*: TapeColour::from_bgr of the deploy scenarios' tape (tape_bgr [40, 40, 210]),
# the window the vision accuracy tests use; change them with the scenario's colour.
vision:
  state_timeout_s: 0.5  # [0.02, 10] s; vehicle/state received longer ago than this: camera distance unknown, frames report NO_CAMERA_DISTANCE
  frame_timeout_s: 1  # [0.1, 60] s; no camera frame for this long: one warning, and one line when frames return
  fault_log_quiet_s: 1  # [0.05, 600] s; a fault kind (bad frame, exception, bad input) is logged once per burst; a burst ends after this long without it (every one is counted)
  feedback_period_s: 0.5  # [0, 10] s; period of camera/feedback (what arrived of camera/image, for the sender's rate); 0 = never
  stats_period_s: 30  # [0, 3600] s; period of the statistics log line; 0 = never (totals are logged at shutdown)
  tape_width_from_mission: true  # true or false; use mission/path's tape_width_m (when within tape.tape_width_m's range) instead of tape.tape_width_m
limits:
  max_width_px: 4096  # [16, 16384] px; wider frames: BAD_FRAME
  max_height_px: 4096  # [16, 16384] px; taller frames: BAD_FRAME
  min_width_px: 16  # [1, 16384] px; narrower frames: BAD_FRAME; at most limits.max_width_px
  min_height_px: 16  # [1, 16384] px; shorter frames: BAD_FRAME; at most limits.max_height_px
  max_bytes: 8388608  # [1024, 268435456] bytes; larger frames: BAD_FRAME (checked before decoding)
  allow_progressive: false  # true or false; accept progressive JPEGs (they cost many decoding passes)
  reduce_above_width_px: 960  # [0, 16384] px; frames wider than this are decoded and measured at half size; 0 = never
  reduce_tape_above_width_px: 480  # [0, 16384] px; the tape of frames wider than this (and not wider than limits.reduce_above_width_px) is measured on a half-size decode, and the tags run on it too unless tags.tag_full_size_decode; 0 = never
tape:
  colour:
    hue_center_deg: 0  # [0, 360] deg; hue of the tape (scenario colour; 0 = red); below 360
    hue_halfwidth_deg: 20  # [2, 90] deg; accepted hue +- this
    sat_min: 103  # [0, 255] 1; minimum HSV saturation of tape pixels (8-bit)
    val_min: 63  # [0, 255] 1; minimum HSV value of tape pixels (8-bit)
    gray_min: 46  # [0, 255] 1; GRAY8 frames: tape intensity at least this (8-bit); at most tape.colour.gray_max
    gray_max: 136  # [0, 255] 1; GRAY8 frames: tape intensity at most this (8-bit)
  tape_width_m: 0.05  # [0.005, 0.5] m; width of the tape (replaced by mission/path's when vision.tape_width_from_mission)
  open_px: 3  # [0, 9] px; opening kernel against speckle: 0 (off) or odd 3..9
  min_length_m: 0.06  # [0.01, 1] m; shortest tape piece kept
  width_tol: 0.25  # [0.1, 0.9] 1; a profile's width may differ from the tape width by this fraction
  fit_half_length_m: 0.15  # [0.03, 0.5] m; fit window, +- along the tape from the crossing
  station_step_m: 0.01  # [0.002, 0.05] m; spacing of the cross-section profiles
  end_margin_m: 0.02  # [0, 0.1] m; the tape must continue this far on both sides of the crossing, else NO_PATH / OUT_OF_VIEW
  max_abs_e3_rad: 1.309  # [0.5, 1.5] rad; a tape closer than this to the lateral axis is refused (LOW_CONFIDENCE): e2 = d / cos e3 is ill-conditioned
  weighted_fit: true  # true or false; tricube-weighted (local) centreline fit instead of a plain one
  max_iterations: 6  # [1, 20] 1; re-centring passes of the fit window
  min_samples: 6  # [3, 100] 1; fewer good profiles: LOW_CONFIDENCE
tags:
  quad_decimate: 2  # [1, 4] 1; AprilTag quad search on an image decimated by this
  quad_sigma: 0  # [0, 2] px; Gaussian blur before the quad search
  min_white_black_diff: 20  # [5, 100] 1; contrast needed for a quad edge, grey levels (library default 5; 20 keeps noise cheap)
  max_hamming: 1  # [0, 2] bits; bit errors corrected
  min_decision_margin: 20  # [0, 255] 1; weaker decodes are dropped
  refine_edges: true  # true or false; snap quad edges to the full-resolution gradient
  tag_every_n_frames: 3  # [1, 30] frames; run the tag detector on every Nth frame
  tag_full_size_decode: false  # true or false; frames whose tape is measured at half size (limits.reduce_tape_above_width_px): decode them again at full size for the tags instead of running the tags on the half-size image with half the quad decimation
  tag_pending_timeout_s: 5  # [0.1, 60] s; a tag seen ahead and not seen again for this long is forgotten
  tag_pass_margin_m: 0  # [-0.2, 0.5] m; a tag counts as passed when its centre is this far ahead of the reference point or less
pipeline:
  min_confidence: 0.4  # [0, 1] 1; fit confidence below this: LOW_CONFIDENCE
  prior_timeout_s: 0.5  # [0, 10] s; the previous valid direction orients the tangent for this long; later the forward axis does
  rho_fallback: "local_fit"  # one of: zero local_fit; curvature before any tag has been passed: 0, or that of the local centreline fit
  rho_fit_max_1_m: 4  # [0, 20] 1/m; clamp of the local_fit fallback curvature
  max_camera_distance_m: 10  # [0.1, 100] m; larger camera distances count as unknown: NO_CAMERA_DISTANCE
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
