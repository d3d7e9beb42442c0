// The vision node: the DDS shell around VisionPipeline (core/vision_pipeline.hpp).
//
// It blocks on a WaitSet (the four readers' data and the shutdown guard). On each wake-up
// it first drains mission/path (a new PathMap -> new tag table, pipeline reset),
// trial/event (TRIAL_START -> pipeline reset: the vehicle jumps back to the start) and
// vehicle/state (camera_distance_m -> h_m), then takes only the NEWEST camera frame
// (take_latest): when it falls behind, the frames in between are skipped, and counted from
// the gaps in the frames' seq, per camera writer (frames lost in transport count too; a
// seq that goes back is logged, not counted). Every processed frame gives one vision/path
// sample with that frame's stamp and seq, valid or not.
//
// h_m: the latest vehicle/state's camera_distance_m if it was RECEIVED (CLOCK_MONOTONIC)
// within vision.state_timeout_s, else NaN, so the core reports NO_CAMERA_DISTANCE.
//
// latency_ms = capture -> receive (receive wall time minus the frame's stamp_ns: the two
// hosts' CLOCK_REALTIME, clamped at 0 against clock skew) + receive -> publish (measured
// on CLOCK_MONOTONIC: decode, detection, conversion). "Receive" is when the node took the
// frame from its reader, so time spent waiting behind the previous frame counts as
// capture -> receive.
//
// Faults never stop the node: a frame the core refuses (BAD_FRAME: undecodable, wrong
// size, unusable intrinsics) or an exception thrown while handling a frame (caught per
// frame; published as BAD_FRAME "internal error") is counted and logged once per burst
// (a burst ends after vision.fault_log_quiet_s without that fault). A non-finite
// camera_distance_m or a PathMap with a non-finite field is dropped the same way.
//
// Single-threaded: run() owns the readers, the writer and the pipeline on the calling
// thread.
#pragma once

#include <cstdint>
#include <string>

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/runtime/runtime.hpp"
#include "services/vision/core/vision_pipeline.hpp"

namespace cohelm::vision {

/// The node's own parameters (keys vision.*).
struct NodeParams {
  /// vehicle/state received longer ago than this: camera distance unknown (NO_CAMERA_DISTANCE).
  /// Default 0.5 (25 periods of the 50 Hz state), range [0.02, 10], s.
  double state_timeout_s{0.5};
  /// No camera frame for this long: one warning (and one line when frames return).
  /// Default 1, range [0.1, 60], s.
  double frame_timeout_s{1.0};
  /// A fault kind is logged again only after this long without it; every one is counted.
  /// Default 1, range [0.05, 600], s.
  double fault_log_quiet_s{1.0};
  /// Period of the statistics log line (frames, skipped, bad, processing and latency).
  /// Default 30, range [0, 3600], s; 0 = never (the totals are logged at shutdown anyway).
  double stats_period_s{30.0};
  /// Period of camera/feedback (what arrived of camera/image: the sender fits its stream to
  /// it). Default 0.5, range [0, 10], s; 0 = never (the sender then keeps its budget).
  double feedback_period_s{0.5};
  /// Take tape.tape_width_m from mission/path's tape_width_m when it lies in the key's range
  /// (else keep the configured value and warn). Default true.
  bool tape_width_from_mission{true};
};

struct Config {
  NodeParams node;
  /// Every VisionConfig field, bound key by key (limits.*, tape.colour.*, tape.*, tags.*,
  /// pipeline.*). limits.max_bytes and pipeline.rho_fallback are bound through the two
  /// fields below (the binder has no size_t or enum), which core_config() folds in.
  VisionConfig vision;
  /// limits.max_bytes. Default 8 MiB, range [1 KiB, 256 MiB], bytes.
  int64_t max_bytes{static_cast<int64_t>(DecodeLimits{}.max_bytes)};
  /// pipeline.rho_fallback: "zero" or "local_fit". Default local_fit.
  std::string rho_fallback{"local_fit"};
  dds::QosConfig qos;
  dds::topics::Names topics;
};

/// Binds every key of Config.
void describe(config::Binder& b, Config& c);

/// The core's configuration of a loaded Config. Throws config::ConfigError naming the key
/// for a value that contradicts another (min above max, an even opening kernel, ...).
VisionConfig core_config(const Config& c);

/// Runs the node until ctx is stopping; returns the exit status (0). Throws
/// config::ConfigError (exit 2) for a rejected Config and dds errors during set-up.
int run(runtime::Context& ctx, const Config& cfg);

}  // namespace cohelm::vision
