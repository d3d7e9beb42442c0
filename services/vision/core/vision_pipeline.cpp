#include "services/vision/core/vision_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include <opencv2/imgproc.hpp>

namespace cohelm::vision {
namespace {

Observation invalid(ObservationStatus s, std::string why) {
  Observation o;
  o.valid = false;
  o.status = s;
  o.reason = std::move(why);
  return o;
}

}  // namespace

std::string_view to_string(ObservationStatus s) {
  switch (s) {
    case ObservationStatus::kOk:
      return "OK";
    case ObservationStatus::kNoPath:
      return "NO_PATH";
    case ObservationStatus::kOutOfView:
      return "OUT_OF_VIEW";
    case ObservationStatus::kBadFrame:
      return "BAD_FRAME";
    case ObservationStatus::kLowConfidence:
      return "LOW_CONFIDENCE";
    case ObservationStatus::kNoCameraDistance:
      return "NO_CAMERA_DISTANCE";
  }
  return "UNKNOWN";
}

const TagInfo* TagTable::find(int id) const {
  for (const TagInfo& t : tags) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

VisionPipeline::VisionPipeline(const VisionConfig& config)
    : config_(config), tape_(config.tape), tag_detector_(config.tags) {}

void VisionPipeline::reset() {
  frames_ = 0;
  prior_t_ns_.reset();
  seen_.clear();
  applied_tag_ = -1;
  tag_rho_1_m_ = 0.0;
}

Observation VisionPipeline::process(const FrameView& frame, const geometry::CameraModel& cam, double h_m,
                                    const TagTable& tags, std::int64_t t_ns) {
  try {
    return run(frame, cam, h_m, tags, t_ns);
  } catch (const std::exception& e) {
    return invalid(ObservationStatus::kBadFrame, std::string("internal error: ") + e.what());
  } catch (...) {
    return invalid(ObservationStatus::kBadFrame, "internal error");
  }
}

Observation VisionPipeline::run(const FrameView& frame, const geometry::CameraModel& cam_in, double h_m,
                                const TagTable& tags, std::int64_t t_ns) {
  const DecodedFrame img = decode_frame(frame, config_.limits, &decoded_, DecodeFor::kTape);
  if (!img.ok) return invalid(ObservationStatus::kBadFrame, img.reason);
  const cv::Mat& any = img.bgr.empty() ? img.gray : img.bgr;
  if (img.width_px != cam_in.width_px || img.height_px != cam_in.height_px) {
    return invalid(ObservationStatus::kBadFrame, "frame size differs from the camera model");
  }
  // A reduced image has its own intrinsics: pixel i covers frame pixels s*i .. s*i+s-1.
  geometry::CameraModel cam = geometry::reduced(cam_in, img.scale);
  if (img.scale > 1) {
    cam.width_px = any.cols;  // libjpeg's reduced output rounds up
    cam.height_px = any.rows;
  }
  if (!(cam.fx_px > 0.0) || !(cam.fy_px > 0.0) || !std::isfinite(cam.cx_px) || !std::isfinite(cam.cy_px) ||
      !std::isfinite(cam.offset_body_m.x) || !std::isfinite(cam.offset_body_m.y)) {
    return invalid(ObservationStatus::kBadFrame, "camera model not usable");
  }
  if (!std::isfinite(h_m) || h_m <= 0.0 || h_m > config_.max_camera_distance_m) {
    return invalid(ObservationStatus::kNoCameraDistance, "camera distance to the surface unknown");
  }
  if (prior_t_ns_ && t_ns < *prior_t_ns_) prior_t_ns_.reset();
  const bool prior_fresh =
      prior_t_ns_ && static_cast<double>(t_ns - *prior_t_ns_) * 1e-9 <= config_.prior_timeout_s;

  TapePrior prior;
  prior.has_direction = prior_fresh;
  prior.e3_rad = prior_e3_rad_;
  const TapeEstimate tape = tape_.detect(any, cam, h_m, prior);

  Observation obs;
  obs.status = tape.status;
  obs.reason = tape.reason;
  obs.confidence = tape.confidence;
  if (tape.status == ObservationStatus::kOk && tape.confidence < config_.min_confidence) {
    obs.status = ObservationStatus::kLowConfidence;
    obs.reason = "fit confidence " + std::to_string(tape.confidence) + " below min_confidence";
  }
  obs.valid = obs.status == ObservationStatus::kOk;
  if (tape.status == ObservationStatus::kOk) {
    obs.rho_fit_1_m = tape.rho_fit_1_m;
    obs.tape_width_m = tape.width_m;
    obs.fit_rms_m = tape.rms_m;
  }

  const int every = std::max(1, config_.tag_every_n_frames);
  if (frames_ % static_cast<std::uint64_t>(every) == 0) {
    // Only the tape's image reduced (limits.reduce_tape_above_width_px): the tags run on it
    // with the quad search of the full size, or on a full-size gray decode of their own.
    const bool tape_only_reduced = img.scale > 1 && !reduces(img.width_px, config_.limits, DecodeFor::kTags);
    DecodedFrame own;
    const DecodedFrame* src = &img;
    geometry::CameraModel tag_cam = cam;
    int reduced_by = tape_only_reduced ? img.scale : 1;
    if (tape_only_reduced && config_.tag_full_size_decode) {
      own = decode_frame(frame, config_.limits, &decoded_tags_, DecodeFor::kTags);
      if (own.ok) {  // (else a library fault: the tags take the tape's image)
        src = &own;
        reduced_by = 1;
        tag_cam = geometry::reduced(cam_in, own.scale);
        tag_cam.width_px = own.gray.empty() ? own.bgr.cols : own.gray.cols;
        tag_cam.height_px = own.gray.empty() ? own.bgr.rows : own.gray.rows;
      }
    }
    const cv::Mat* gray = &src->gray;
    if (src->gray.empty()) {
      cv::cvtColor(src->bgr, gray_, cv::COLOR_BGR2GRAY);
      gray = &gray_;
    }
    obs.tags_run = true;
    update_tags(tag_detector_.detect(*gray, reduced_by), tag_cam, h_m, tags,
                tape.status == ObservationStatus::kOk ? &tape : nullptr, t_ns, obs);
  }
  ++frames_;

  obs.last_tag_id = applied_tag_;
  if (obs.valid) {
    obs.e2_m = tape.e2_m;
    obs.e3_rad = tape.e3_rad;
    if (applied_tag_ >= 0) {
      obs.rho_1_m = tag_rho_1_m_;
      obs.rho_from_tag = true;
    } else if (config_.rho_fallback == RhoFallback::kLocalFit) {
      obs.rho_1_m = std::clamp(tape.rho_fit_1_m, -config_.rho_fit_max_1_m, config_.rho_fit_max_1_m);
    }
    prior_t_ns_ = t_ns;
    prior_e3_rad_ = tape.e3_rad;
  }
  return obs;
}

void VisionPipeline::update_tags(const std::vector<TagDetection>& dets, const geometry::CameraModel& cam,
                                 double h_m, const TagTable& table, const TapeEstimate* tape,
                                 std::int64_t t_ns, Observation& obs) {
  // The local path direction at the reference point: the tape's when seen, else the
  // last known one, else the vehicle's forward axis.
  const geometry::Vec2 ref = cam.offset_body_m;
  geometry::Vec2 base = ref;
  double dir = 0.0;
  if (tape != nullptr) {
    base = ref + geometry::Vec2{0.0, tape->e2_m};
    dir = tape->e3_rad;
  } else if (prior_t_ns_) {
    dir = prior_e3_rad_;
  }
  // Reversing, "behind" in the direction of travel is ahead along the vehicle's heading.
  const double travel = table.reverse ? -1.0 : 1.0;
  const geometry::Vec2 t_hat{travel * std::cos(dir), travel * std::sin(dir)};

  int passed = -1;
  double passed_along = -1e18;
  int initial = -1;
  double initial_along = -1e18;
  for (const TagDetection& d : dets) {
    obs.tag_ids.push_back(d.id);
    if (table.find(d.id) == nullptr) continue;
    const geometry::Vec2 p = geometry::unproject_body(cam, d.center, h_m);
    const double along = geometry::dot(p - base, t_hat);
    const bool behind = along <= config_.tag_pass_margin_m;
    const auto it = seen_.find(d.id);
    // Several passes in one frame: the one nearest behind the reference point is the latest.
    if (it != seen_.end() && behind && it->second.along_m > config_.tag_pass_margin_m &&
        along > passed_along) {
      passed = d.id;
      passed_along = along;
    }
    if (applied_tag_ < 0 && it == seen_.end() && behind && along > initial_along) {
      initial = d.id;
      initial_along = along;
    }
    seen_[d.id] = SeenTag{along, t_ns};
  }
  const int chosen = passed >= 0 ? passed : initial;
  if (const TagInfo* info = chosen >= 0 ? table.find(chosen) : nullptr; info != nullptr) {
    applied_tag_ = chosen;
    tag_rho_1_m_ = info->curvature_after_1_m;
  }
  const auto timeout_ns = static_cast<std::int64_t>(config_.tag_pending_timeout_s * 1e9);
  for (auto it = seen_.begin(); it != seen_.end();) {
    it = (t_ns - it->second.last_seen_ns > timeout_ns) ? seen_.erase(it) : std::next(it);
  }
}

}  // namespace cohelm::vision
