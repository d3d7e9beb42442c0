// The vision core: one call per camera frame, frame bytes in, path observation out.
//
//   Observation obs = pipeline.process(frame, camera, h_m, tag_table, t_ns);
//
// process() decodes the frame under hard limits (frame_decoder.hpp), finds the tape and
// measures e2, e3 where it crosses the vehicle's lateral axis through the reference point
// (the paper's reference robot, e1 = 0; tape_detector.hpp), detects AprilTags every Nth
// frame (tag_detector.hpp) and keeps the curvature state:
//
// Curvature rho. Each tag of the table announces the curvature of the path after it.
// A tag's curvature is applied when the reference point PASSES the tag: the tag's
// position projected on the local path tangent goes from ahead of the reference point
// (> tag_pass_margin_m) to at-or-behind it. (Switching when a tag first comes into view
// would switch ~0.4 m early, since the camera sees that far ahead.) Before any tag has
// been passed, the first table tag seen already behind the reference point is applied
// (a start in the middle of a curve). Until a tag has been applied, rho is the
// fallback: the curvature of the local quadratic centreline fit (RhoFallback::kLocalFit,
// default) or 0 (kZero); rho_from_tag says which. Reversing past a tag does not undo it.
//
// Direction. The tangent is oriented like the previous valid estimate if that is not
// older than prior_timeout_s, else toward the vehicle's forward axis (|e3| <= 90 deg).
//
// Invalid frames: valid = false, a status and a reason, e2 = e3 = rho = 0 (the paper's
// way of switching the assistance off). process() never throws.
//
// Ownership / thread-safety: a VisionPipeline owns its detectors, scratch images and the
// curvature/direction state; move-only, not thread-safe: one instance per camera stream.
// Deterministic: the same frames with the same arguments give the same observations.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "common/geometry/camera.hpp"
#include "services/vision/core/frame_decoder.hpp"
#include "services/vision/core/observation.hpp"
#include "services/vision/core/tag_detector.hpp"
#include "services/vision/core/tape_detector.hpp"

namespace cohelm::vision {

/// One entry of the tag table (mission/path).
struct TagInfo {
  int id{-1};
  /// curvature of the path after the tag in the direction of travel, > 0 turns left
  /// (along the path's increasing s, which is the vehicle's heading also when reversing), 1/m
  double curvature_after_1_m{0.0};
};

/// Tag id -> curvature after it. Unknown ids are reported in tag_ids but change nothing.
struct TagTable {
  std::vector<TagInfo> tags;
  /// Issue 15: the vehicle travels backwards (mission/path's reverse). A tag is then passed
  /// when it goes from behind the reference point to ahead of it, and the start rule takes
  /// a tag first seen already ahead.
  bool reverse{false};
  const TagInfo* find(int id) const;
};

enum class RhoFallback : std::uint8_t {
  kZero = 0,      ///< rho = 0 until a tag has been passed
  kLocalFit = 1,  ///< rho = curvature of the local centreline fit, clamped to rho_fit_max_1_m
};

struct VisionConfig {
  DecodeLimits limits;
  TapeParams tape;
  TagParams tags;
  int tag_every_n_frames{3};  ///< run the tag detector on every Nth frame (10 Hz at 30 fps is plenty to pass
                              ///< a tag), default 3, range 1..30
  /// Frames whose tape is measured at half size (limits.reduce_tape_above_width_px): true =
  /// the tags get a full-size gray decode of their own; false (default) = they run on the
  /// same half-size image with half the quad decimation (the same search grid), which finds
  /// the same tags in bench_vision's frames and saves that decode (issue 13).
  bool tag_full_size_decode{false};
  double min_confidence{0.4};   ///< below -> LOW_CONFIDENCE, default 0.4, range 0..1
  double prior_timeout_s{0.5};  ///< direction prior usable this long, default 0.5, range 0..10, s
  double tag_pending_timeout_s{
      5.0};  ///< a tag seen ahead is forgotten after this long unseen, default 5, range 0.1..60, s
  double tag_pass_margin_m{
      0.0};  ///< a tag counts as passed within this distance ahead, default 0, range -0.2..0.5, m
  RhoFallback rho_fallback{RhoFallback::kLocalFit};  ///< default kLocalFit
  double rho_fit_max_1_m{4.0};         ///< clamp of the fallback curvature, default 4, range 0..20, 1/m
  double max_camera_distance_m{10.0};  ///< larger distances are "unknown", default 10, range 0.1..100, m
};

class VisionPipeline {
 public:
  explicit VisionPipeline(const VisionConfig& config);

  /// frame: the bytes and their encoding (borrowed for the call); cam: intrinsics and
  /// optical-centre offset for this frame (its size must equal the frame's);
  /// h_m: camera -> surface distance, m (NaN or <= 0 when unknown);
  /// tags: the current tag table; t_ns: capture time of the frame, ns (any epoch,
  /// non-decreasing; a step back resets the direction prior).
  Observation process(const FrameView& frame, const geometry::CameraModel& cam, double h_m,
                      const TagTable& tags, std::int64_t t_ns);

  /// Forgets the direction prior and the curvature state (e.g. a new trial or path).
  void reset();

  const VisionConfig& config() const { return config_; }

 private:
  struct SeenTag {
    double along_m{0.0};
    std::int64_t last_seen_ns{0};
  };

  Observation run(const FrameView& frame, const geometry::CameraModel& cam_in, double h_m,
                  const TagTable& tags, std::int64_t t_ns);
  void update_tags(const std::vector<TagDetection>& dets, const geometry::CameraModel& cam, double h_m,
                   const TagTable& table, const TapeEstimate* tape, std::int64_t t_ns, Observation& obs);

  VisionConfig config_;
  TapeDetector tape_;
  TagDetector tag_detector_;
  cv::Mat decoded_;       ///< the decoded image's buffer, kept between frames
  cv::Mat decoded_tags_;  ///< the tags' own decode (limits.reduce_tape_above_width_px), kept too
  cv::Mat gray_;
  std::uint64_t frames_{0};
  std::optional<std::int64_t> prior_t_ns_;
  double prior_e3_rad_{0.0};
  std::map<int, SeenTag> seen_;
  int applied_tag_{-1};
  double tag_rho_1_m_{0.0};
};

}  // namespace cohelm::vision
