#include "services/vision/vision_node.hpp"

#include "common/runtime/burst.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "common/dds/json.hpp"
#include "common/dds/text.hpp"
#include "common/dds/typed.hpp"
#include "common/dds/waitset.hpp"
#include "common/geometry/frames.hpp"

namespace cohelm::vision {

// Ranges that other checks refer to.
constexpr double kTapeWidthMinM = 0.005;
constexpr double kTapeWidthMaxM = 0.5;
constexpr int kMaxFramePx = 16384;

void describe(config::Binder& b, Config& c) {
  NodeParams& n = c.node;
  b.num("vision.state_timeout_s", n.state_timeout_s, 0.02, 10.0, "s",
        "vehicle/state received longer ago than this: camera distance unknown, frames report "
        "NO_CAMERA_DISTANCE");
  b.num("vision.frame_timeout_s", n.frame_timeout_s, 0.1, 60.0, "s",
        "no camera frame for this long: one warning, and one line when frames return");
  b.num("vision.fault_log_quiet_s", n.fault_log_quiet_s, 0.05, 600.0, "s",
        "a fault kind (bad frame, exception, bad input) is logged once per burst; a burst ends after this "
        "long without it (every one is counted)");
  b.num("vision.feedback_period_s", n.feedback_period_s, 0.0, 10.0, "s",
        "period of camera/feedback (what arrived of camera/image, for the sender's rate); 0 = never");
  b.num("vision.stats_period_s", n.stats_period_s, 0.0, 3600.0, "s",
        "period of the statistics log line; 0 = never (totals are logged at shutdown)");
  b.flag(
      "vision.tape_width_from_mission", n.tape_width_from_mission,
      "use mission/path's tape_width_m (when within tape.tape_width_m's range) instead of tape.tape_width_m");

  DecodeLimits& l = c.vision.limits;
  b.integer("limits.max_width_px", l.max_width_px, 16, kMaxFramePx, "px", "wider frames: BAD_FRAME");
  b.integer("limits.max_height_px", l.max_height_px, 16, kMaxFramePx, "px", "taller frames: BAD_FRAME");
  b.integer("limits.min_width_px", l.min_width_px, 1, kMaxFramePx, "px",
            "narrower frames: BAD_FRAME; at most limits.max_width_px");
  b.integer("limits.min_height_px", l.min_height_px, 1, kMaxFramePx, "px",
            "shorter frames: BAD_FRAME; at most limits.max_height_px");
  b.integer("limits.max_bytes", c.max_bytes, int64_t{1} << 10, int64_t{256} << 20, "bytes",
            "larger frames: BAD_FRAME (checked before decoding)");
  b.flag("limits.allow_progressive", l.allow_progressive,
         "accept progressive JPEGs (they cost many decoding passes)");
  b.integer("limits.reduce_above_width_px", l.reduce_above_width_px, 0, kMaxFramePx, "px",
            "frames wider than this are decoded and measured at half size; 0 = never");
  b.integer("limits.reduce_tape_above_width_px", l.reduce_tape_above_width_px, 0, kMaxFramePx, "px",
            "the tape of frames wider than this (and not wider than limits.reduce_above_width_px) is "
            "measured on a half-size decode, and the tags run on it too unless tags.tag_full_size_decode; "
            "0 = never");

  TapeColour& col = c.vision.tape.colour;
  b.num("tape.colour.hue_center_deg", col.hue_center_deg, 0.0, 360.0, "deg",
        "hue of the tape (scenario colour; 0 = red); below 360");
  b.num("tape.colour.hue_halfwidth_deg", col.hue_halfwidth_deg, 2.0, 90.0, "deg", "accepted hue +- this");
  b.integer("tape.colour.sat_min", col.sat_min, 0, 255, "1", "minimum HSV saturation of tape pixels (8-bit)");
  b.integer("tape.colour.val_min", col.val_min, 0, 255, "1", "minimum HSV value of tape pixels (8-bit)");
  b.integer("tape.colour.gray_min", col.gray_min, 0, 255, "1",
            "GRAY8 frames: tape intensity at least this (8-bit); at most tape.colour.gray_max");
  b.integer("tape.colour.gray_max", col.gray_max, 0, 255, "1",
            "GRAY8 frames: tape intensity at most this (8-bit)");

  TapeParams& t = c.vision.tape;
  b.num("tape.tape_width_m", t.tape_width_m, kTapeWidthMinM, kTapeWidthMaxM, "m",
        "width of the tape (replaced by mission/path's when vision.tape_width_from_mission)");
  b.integer("tape.open_px", t.open_px, 0, 9, "px", "opening kernel against speckle: 0 (off) or odd 3..9");
  b.num("tape.min_length_m", t.min_length_m, 0.01, 1.0, "m", "shortest tape piece kept");
  b.num("tape.width_tol", t.width_tol, 0.1, 0.9, "1",
        "a profile's width may differ from the tape width by this fraction");
  b.num("tape.fit_half_length_m", t.fit_half_length_m, 0.03, 0.5, "m",
        "fit window, +- along the tape from the crossing");
  b.num("tape.station_step_m", t.station_step_m, 0.002, 0.05, "m", "spacing of the cross-section profiles");
  b.num("tape.end_margin_m", t.end_margin_m, 0.0, 0.1, "m",
        "the tape must continue this far on both sides of the crossing, else NO_PATH / OUT_OF_VIEW");
  b.num("tape.max_abs_e3_rad", t.max_abs_e3_rad, 0.5, 1.5, "rad",
        "a tape closer than this to the lateral axis is refused (LOW_CONFIDENCE): e2 = d / cos e3 is "
        "ill-conditioned");
  b.flag("tape.weighted_fit", t.weighted_fit,
         "tricube-weighted (local) centreline fit instead of a plain one");
  b.integer("tape.max_iterations", t.max_iterations, 1, 20, "1", "re-centring passes of the fit window");
  b.integer("tape.min_samples", t.min_samples, 3, 100, "1", "fewer good profiles: LOW_CONFIDENCE");

  TagParams& g = c.vision.tags;
  b.num("tags.quad_decimate", g.quad_decimate, 1.0, 4.0, "1",
        "AprilTag quad search on an image decimated by this");
  b.num("tags.quad_sigma", g.quad_sigma, 0.0, 2.0, "px", "Gaussian blur before the quad search");
  b.integer("tags.min_white_black_diff", g.min_white_black_diff, 5, 100, "1",
            "contrast needed for a quad edge, grey levels (library default 5; 20 keeps noise cheap)");
  b.integer("tags.max_hamming", g.max_hamming, 0, 2, "bits", "bit errors corrected");
  b.num("tags.min_decision_margin", g.min_decision_margin, 0.0, 255.0, "1", "weaker decodes are dropped");
  b.flag("tags.refine_edges", g.refine_edges, "snap quad edges to the full-resolution gradient");
  b.integer("tags.tag_every_n_frames", c.vision.tag_every_n_frames, 1, 30, "frames",
            "run the tag detector on every Nth frame");
  b.flag("tags.tag_full_size_decode", c.vision.tag_full_size_decode,
         "frames whose tape is measured at half size (limits.reduce_tape_above_width_px): decode them again "
         "at full size for the tags instead of running the tags on the half-size image with half the quad "
         "decimation");
  b.num("tags.tag_pending_timeout_s", c.vision.tag_pending_timeout_s, 0.1, 60.0, "s",
        "a tag seen ahead and not seen again for this long is forgotten");
  b.num("tags.tag_pass_margin_m", c.vision.tag_pass_margin_m, -0.2, 0.5, "m",
        "a tag counts as passed when its centre is this far ahead of the reference point or less");

  VisionConfig& v = c.vision;
  b.num("pipeline.min_confidence", v.min_confidence, 0.0, 1.0, "1",
        "fit confidence below this: LOW_CONFIDENCE");
  b.num("pipeline.prior_timeout_s", v.prior_timeout_s, 0.0, 10.0, "s",
        "the previous valid direction orients the tangent for this long; later the forward axis does");
  b.text("pipeline.rho_fallback", c.rho_fallback,
         "curvature before any tag has been passed: 0, or that of the local centreline fit",
         {"zero", "local_fit"});
  b.num("pipeline.rho_fit_max_1_m", v.rho_fit_max_1_m, 0.0, 20.0, "1/m",
        "clamp of the local_fit fallback curvature");
  b.num("pipeline.max_camera_distance_m", v.max_camera_distance_m, 0.1, 100.0, "m",
        "larger camera distances count as unknown: NO_CAMERA_DISTANCE");

  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

VisionConfig core_config(const Config& c) {
  VisionConfig v = c.vision;
  v.limits.max_bytes = static_cast<std::size_t>(c.max_bytes);
  v.rho_fallback = c.rho_fallback == "zero" ? RhoFallback::kZero : RhoFallback::kLocalFit;
  auto fail = [](const std::string& m) { throw config::ConfigError(m); };
  if (v.limits.min_width_px > v.limits.max_width_px)
    fail("limits.min_width_px: " + std::to_string(v.limits.min_width_px) + " exceeds limits.max_width_px");
  if (v.limits.min_height_px > v.limits.max_height_px)
    fail("limits.min_height_px: " + std::to_string(v.limits.min_height_px) + " exceeds limits.max_height_px");
  if (v.tape.colour.gray_min > v.tape.colour.gray_max)
    fail("tape.colour.gray_min: " + std::to_string(v.tape.colour.gray_min) + " exceeds tape.colour.gray_max");
  if (!(v.tape.colour.hue_center_deg < 360.0)) fail("tape.colour.hue_center_deg: must be below 360");
  if (v.tape.open_px != 0 && (v.tape.open_px < 3 || v.tape.open_px % 2 == 0))
    fail("tape.open_px: " + std::to_string(v.tape.open_px) + " is neither 0 nor odd in 3..9");
  return v;
}

namespace {

using ImageMsg = cohelm_camera_CameraImage;
using FeedbackMsg = cohelm_camera_CameraFeedback;
using PathMsg = cohelm_perception_PathObservation;
using StateMsg = cohelm_vehicle_VehicleState;
using MissionMsg = cohelm_mission_PathMap;
using EventMsg = cohelm_mission_TrialEvent;

// The core mirrors the IDL enums value for value, so the node converts with static_cast.
static_assert(msgs::EnumInfo<cohelm_perception_ObservationStatus>::names.size() ==
              static_cast<std::size_t>(ObservationStatus::kNoCameraDistance) + 1);
static_assert(static_cast<int>(cohelm_perception_OBS_BAD_FRAME) ==
              static_cast<int>(ObservationStatus::kBadFrame));
static_assert(static_cast<int>(cohelm_perception_OBS_NO_CAMERA_DISTANCE) ==
              static_cast<int>(ObservationStatus::kNoCameraDistance));
static_assert(msgs::EnumInfo<cohelm_camera_Encoding>::names.size() ==
              static_cast<std::size_t>(Encoding::kBgr8) + 1);
static_assert(static_cast<int>(cohelm_camera_ENCODING_GRAY8) == static_cast<int>(Encoding::kGray8));

// PathObservation.tag_ids is sequence<int32, 16>.
constexpr std::size_t kMaxTagIds = 16;
constexpr std::string_view kTagFamily = "tag36h11";  // the only family the core detects

using dds::text_of;

// What the node logs once per burst; every occurrence is counted.
enum class Fault : std::uint8_t {
  kBadFrame,
  kException,
  kBadState,
  kBadMission,
  kWrite,
  kSeqBack,
  kTagIds,
  kCount
};

using FaultLog = runtime::BurstLimiter<Fault>;

// Statistics of the frames handled in one stats window.
struct Window {
  std::uint64_t frames{0};
  double proc_sum_ms{0.0};
  double proc_max_ms{0.0};
  double latency_max_ms{0.0};
  void add(double proc_ms, double latency_ms) {
    ++frames;
    proc_sum_ms += proc_ms;
    proc_max_ms = std::max(proc_max_ms, proc_ms);
    latency_max_ms = std::max(latency_max_ms, latency_ms);
  }
};

bool same_table(const TagTable& a, const TagTable& b) {
  return a.reverse == b.reverse && a.tags.size() == b.tags.size() &&
         std::equal(a.tags.begin(), a.tags.end(), b.tags.begin(), [](const TagInfo& x, const TagInfo& y) {
           return x.id == y.id && x.curvature_after_1_m == y.curvature_after_1_m;
         });
}

Observation internal_error(const std::string& what) {
  Observation o;
  o.status = ObservationStatus::kBadFrame;
  o.reason = "internal error: " + what;
  return o;
}

class VisionNode {
 public:
  VisionNode(runtime::Context& ctx, const Config& cfg, const VisionConfig& core)
      : ctx_(ctx),
        cfg_(cfg),
        core_cfg_(core),
        pipeline_(core),
        faults_(cfg.node.fault_log_quiet_s),
        image_r_(ctx.participant(), cfg.topics.camera_image, dds::Profile::Sensor, cfg.qos),
        state_r_(ctx.participant(), cfg.topics.vehicle_state, dds::Profile::Sensor, cfg.qos),
        mission_r_(ctx.participant(), cfg.topics.mission_path, dds::Profile::Latched, cfg.qos),
        event_r_(ctx.participant(), cfg.topics.trial_event, dds::Profile::Latched, cfg.qos),
        path_w_(ctx.participant(), cfg.topics.vision_path, dds::Profile::Command, cfg.qos),
        // Counts every frame that arrives, also those the pipeline skips because it is busy:
        // the sender must learn what the link delivers, not what this CPU keeps up with.
        arrivals_r_(ctx.participant(), cfg.topics.camera_image, dds::Profile::Sensor, cfg.qos, true, 32),
        feedback_w_(ctx.participant(), cfg.topics.camera_feedback, dds::Profile::Sensor, cfg.qos),
        ws_(ctx.participant()),
        prev_drain_ns_(runtime::mono_ns()) {
    ws_.attach(image_r_.data_condition(), kFrameCookie);
    ws_.attach(state_r_.data_condition(), kInputCookie);
    ws_.attach(mission_r_.data_condition(), kInputCookie);
    ws_.attach(event_r_.data_condition(), kInputCookie);
    ws_.attach(ctx.stop_condition(), kStopCookie);
  }

  int spin() {
    ctx_.log().info(
        "tape width {} m, tags every {} frame(s), rho fallback {}; vehicle/state timeout {} s; publishing {}",
        core_cfg_.tape.tape_width_m, core_cfg_.tag_every_n_frames, cfg_.rho_fallback,
        cfg_.node.state_timeout_s, cfg_.topics.vision_path);
    const double start_s = runtime::mono_s();
    last_frame_s_ = start_s;
    next_stats_s_ = start_s + cfg_.node.stats_period_s;
    next_feedback_s_ = start_s + cfg_.node.feedback_period_s;
    feedback_start_ns_ = dds::now_ns();
    // Wake at least this often to notice a missing camera and to log statistics.
    const auto wake = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(std::min(0.25, 0.5 * cfg_.node.frame_timeout_s)));
    while (!ctx_.stopping()) {
      ws_.wait(wake);
      if (ctx_.stopping()) break;
      const std::int64_t now_ns = runtime::mono_ns();
      const double now_s = static_cast<double>(now_ns) * 1e-9;
      drain_inputs(prev_drain_ns_, now_s);
      prev_drain_ns_ = now_ns;

      dds_sample_info_t si{};
      if (image_r_.take_latest(frame_, &si)) {
        const std::int64_t recv_wall_ns = dds::now_ns();
        on_frame(frame_.get(), si.publication_handle, runtime::mono_ns(), recv_wall_ns);
      }
      count_arrivals();
      if (cfg_.node.feedback_period_s > 0.0 && runtime::mono_s() >= next_feedback_s_) {
        publish_feedback();
        next_feedback_s_ += cfg_.node.feedback_period_s;
        if (next_feedback_s_ < runtime::mono_s())
          next_feedback_s_ = runtime::mono_s() + cfg_.node.feedback_period_s;
      }
      watch_camera(runtime::mono_s());
      flush_status(runtime::mono_s());
      if (cfg_.node.stats_period_s > 0.0 && runtime::mono_s() >= next_stats_s_) {
        log_stats();
        next_stats_s_ = runtime::mono_s() + cfg_.node.stats_period_s;
      }
    }
    ctx_.log().info(
        "totals: frames {} processed, {} skipped or lost, {} bad, {} errors; observations {} valid, {} "
        "invalid; camera distance unknown on {}",
        processed_, skipped_, faults_.count(Fault::kBadFrame), faults_.count(Fault::kException), valid_,
        processed_ - valid_, by_status_[static_cast<std::size_t>(ObservationStatus::kNoCameraDistance)]);
    return 0;
  }

 private:
  static constexpr dds_attach_t kFrameCookie = 1;
  static constexpr dds_attach_t kInputCookie = 2;
  static constexpr dds_attach_t kStopCookie = 3;
  static constexpr std::size_t kMaxWriters = 16;

  struct Arrivals {
    std::uint32_t first_seq{0};
    std::uint32_t last_seq{0};
    std::uint32_t frames{0};
    std::uint64_t bytes{0};
  };

  void count_arrivals() {
    arrivals_r_.take_each([&](const ImageMsg& im, const dds_sample_info_t& si) {
      Arrivals& a = arrivals_[si.publication_handle];
      if (a.frames == 0 || im.seq < a.first_seq) a.first_seq = im.seq;
      if (a.frames == 0 || im.seq > a.last_seq) a.last_seq = im.seq;
      ++a.frames;
      a.bytes += im.data._length;
    });
  }

  // One report per window, of the camera writer that delivered most (there is one in a
  // field run; a second is a fault or a test); frames_received 0 when nothing arrived, so
  // that a sender whose every frame is lost on the link learns it too.
  void publish_feedback() {
    const std::int64_t now = dds::now_ns();
    FeedbackMsg fb{};
    fb.stamp_ns = now;
    fb.window_s = static_cast<double>(now - feedback_start_ns_) * 1e-9;
    for (const auto& [handle, a] : arrivals_) {
      if (a.frames > fb.frames_received) {
        fb.first_seq = a.first_seq;
        fb.last_seq = a.last_seq;
        fb.frames_received = a.frames;
        fb.bytes_received = a.bytes;
      }
    }
    if (fb.window_s > 0.0) feedback_w_.write(fb);
    arrivals_.clear();
    feedback_start_ns_ = now;
  }

  // recv_ns: the previous drain's time, a lower bound of when every sample taken now
  // arrived, so a state sample's age is never underestimated.
  void drain_inputs(std::int64_t recv_ns, double now_s) {
    mission_r_.take_each([&](const MissionMsg& m, const dds_sample_info_t&) { on_mission(m, now_s); });
    event_r_.take_each([&](const EventMsg& e, const dds_sample_info_t&) { on_event(e); });
    state_r_.take_each([&](const StateMsg& s, const dds_sample_info_t&) {
      if (!std::isfinite(s.camera_distance_m)) {
        if (faults_.first_of_burst(Fault::kBadState, now_s))
          ctx_.log().warn(
              "{}: dropping samples with a non-finite camera_distance_m (logged once per burst; {} so far)",
              state_r_.topic_name(), faults_.count(Fault::kBadState));
        return;
      }
      camera_distance_m_ = s.camera_distance_m;
      state_recv_ns_ = recv_ns;
    });
  }

  void on_mission(const MissionMsg& m, double now_s) {
    if (!dds::all_finite(m)) {
      if (faults_.first_of_burst(Fault::kBadMission, now_s))
        ctx_.log().warn("{}: dropping a map with non-finite fields (logged once per burst; {} so far)",
                        mission_r_.topic_name(), faults_.count(Fault::kBadMission));
      return;
    }
    TagTable table;
    table.reverse = m.reverse;
    for (std::uint32_t i = 0; i < m.tags._length; ++i)
      table.tags.push_back({m.tags._buffer[i].id, m.tags._buffer[i].curvature_1_m});
    const std::string name = text_of(m.name);
    // The topic is latched: the same map comes again after a rediscovery; only a new one
    // (another stamp, name or table) means a new mission and resets the pipeline.
    if (mission_stamp_ns_ && *mission_stamp_ns_ == m.stamp_ns && mission_name_ == name &&
        same_table(table, tags_))
      return;
    mission_stamp_ns_ = m.stamp_ns;
    mission_name_ = name;
    tags_ = std::move(table);

    double width_m = core_cfg_.tape.tape_width_m;
    if (cfg_.node.tape_width_from_mission) {
      if (m.tape_width_m >= kTapeWidthMinM && m.tape_width_m <= kTapeWidthMaxM) {
        width_m = m.tape_width_m;
      } else {
        ctx_.log().warn("{}: tape_width_m {} outside [{}, {}] m; keeping {} m", mission_r_.topic_name(),
                        m.tape_width_m, kTapeWidthMinM, kTapeWidthMaxM, width_m);
      }
    }
    if (width_m != core_cfg_.tape.tape_width_m) {
      core_cfg_.tape.tape_width_m = width_m;
      pipeline_ = VisionPipeline(core_cfg_);
    } else {
      pipeline_.reset();
    }
    const std::string family = text_of(m.tag_family);
    ctx_.log().info("{} '{}': {} tags, tape width {} m; pipeline reset", mission_r_.topic_name(), name,
                    tags_.tags.size(), width_m);
    if (!family.empty() && family != kTagFamily)
      ctx_.log().warn("{}: tag family '{}' is not {}: its tags will not be detected", mission_r_.topic_name(),
                      family, kTagFamily);
  }

  void on_event(const EventMsg& e) {
    if (e.kind != cohelm_mission_EVENT_TRIAL_START) return;
    // Latched too: the same start may come again after a rediscovery.
    if (start_ && start_->first == e.stamp_ns && start_->second == e.trial_index) return;
    start_ = std::make_pair(e.stamp_ns, e.trial_index);
    pipeline_.reset();
    ctx_.log().info("trial {} start: pipeline reset (direction prior, curvature and tags forgotten)",
                    e.trial_index);
  }

  double camera_distance(std::int64_t now_ns) {
    const bool fresh =
        state_recv_ns_ && static_cast<double>(now_ns - *state_recv_ns_) * 1e-9 <= cfg_.node.state_timeout_s;
    if (!distance_known_ || fresh != *distance_known_) {
      if (fresh)
        ctx_.log().info("camera distance known: {:.3f} m", camera_distance_m_);
      else
        ctx_.log().warn("camera distance unknown: no {} within {} s; frames report NO_CAMERA_DISTANCE",
                        state_r_.topic_name(), cfg_.node.state_timeout_s);
      distance_known_ = fresh;
    }
    return fresh ? camera_distance_m_ : std::numeric_limits<double>::quiet_NaN();
  }

  // Counts the frames between this one and the previous one processed from the same
  // writer (seq counts per camera; a second writer, e.g. a replay, has its own).
  void note_seq(dds_instance_handle_t writer, std::uint32_t seq, double now_s) {
    const auto it = last_seq_.find(writer);
    if (it == last_seq_.end()) {
      // Writers come and go (a restarted vehicle_io is a new one); keep the map small.
      if (last_seq_.size() >= kMaxWriters) last_seq_.clear();
      last_seq_.emplace(writer, seq);
      return;
    }
    if (seq > it->second) {
      skipped_ += seq - it->second - 1;
    } else if (faults_.first_of_burst(Fault::kSeqBack, now_s)) {
      ctx_.log().warn("{}: frame seq of one writer went from {} to {} (logged once per burst)",
                      image_r_.topic_name(), it->second, seq);
    }
    it->second = seq;
  }

  void on_frame(const ImageMsg& im, dds_instance_handle_t writer, std::int64_t recv_mono_ns,
                std::int64_t recv_wall_ns) {
    const double now_s = static_cast<double>(recv_mono_ns) * 1e-9;
    if (camera_missing_)
      ctx_.log().info("{}: frames again after {:.1f} s", image_r_.topic_name(), now_s - last_frame_s_);
    camera_missing_ = false;
    last_frame_s_ = now_s;
    Observation obs;
    try {
      note_seq(writer, im.seq, now_s);
      const double h_m = camera_distance(recv_mono_ns);
      // Cyclone's writer refuses an out-of-range enum, but an encoding added to the IDL
      // later (or another DDS) can still deliver one: never cast it blindly.
      const auto enc = static_cast<long long>(im.encoding);
      if (enc < 0 || enc >= static_cast<long long>(msgs::EnumInfo<cohelm_camera_Encoding>::names.size())) {
        obs.status = ObservationStatus::kBadFrame;
        obs.reason = "unknown encoding " + std::to_string(enc);
      } else {
        geometry::CameraModel cam;
        cam.width_px = im.width;
        cam.height_px = im.height;
        cam.fx_px = im.fx_px;
        cam.fy_px = im.fy_px;
        cam.cx_px = im.cx_px;
        cam.cy_px = im.cy_px;
        cam.offset_body_m = {im.offset_xi_m, im.offset_eta_m};
        const FrameView view{std::span<const std::uint8_t>(im.data._buffer, im.data._length),
                             static_cast<Encoding>(im.encoding), im.width, im.height};
        obs = pipeline_.process(view, cam, h_m, tags_, im.stamp_ns);
      }
    } catch (const std::exception& e) {
      obs = internal_error(e.what());
      if (faults_.first_of_burst(Fault::kException, now_s))
        ctx_.log().error("frame {}: {} (logged once per burst; {} so far)", im.seq, obs.reason,
                         faults_.count(Fault::kException));
    } catch (...) {
      obs = internal_error("unknown exception");
      if (faults_.first_of_burst(Fault::kException, now_s))
        ctx_.log().error("frame {}: {} ({} so far)", im.seq, obs.reason, faults_.count(Fault::kException));
    }
    if (obs.status == ObservationStatus::kBadFrame && obs.reason.rfind("internal error", 0) != 0 &&
        faults_.first_of_burst(Fault::kBadFrame, now_s)) {
      ctx_.log().warn("bad frame {} ({} bytes): {} (logged once per burst; {} bad frames so far)", im.seq,
                      im.data._length, obs.reason, faults_.count(Fault::kBadFrame));
    }
    publish(obs, im, recv_mono_ns, recv_wall_ns, now_s);
  }

  void publish(const Observation& o, const ImageMsg& im, std::int64_t recv_mono_ns, std::int64_t recv_wall_ns,
               double now_s) {
    std::array<std::int32_t, kMaxTagIds> ids{};
    const std::size_t n_ids = std::min(o.tag_ids.size(), kMaxTagIds);
    std::copy_n(o.tag_ids.begin(), n_ids, ids.begin());
    if (o.tag_ids.size() > kMaxTagIds && faults_.first_of_burst(Fault::kTagIds, now_s))
      ctx_.log().warn("frame {}: {} tags detected, {} published", im.seq, o.tag_ids.size(), kMaxTagIds);

    PathMsg m{};
    m.frame_stamp_ns = im.stamp_ns;
    m.frame_recv_ns = recv_wall_ns;
    m.frame_seq = im.seq;
    m.valid = o.valid;
    m.status = static_cast<cohelm_perception_ObservationStatus>(o.status);
    m.e2_m = o.e2_m;
    m.e3_rad = o.e3_rad;
    m.rho_1_m = o.rho_1_m;
    m.rho_from_tag = o.rho_from_tag;
    m.confidence = o.confidence;
    m.last_tag_id = o.last_tag_id;
    m.tag_ids._buffer = ids.data();
    m.tag_ids._length = static_cast<std::uint32_t>(n_ids);
    m.tag_ids._maximum = static_cast<std::uint32_t>(kMaxTagIds);
    m.tag_ids._release = false;
    const double capture_to_recv_ms = std::max(0.0, static_cast<double>(recv_wall_ns - im.stamp_ns) * 1e-6);
    const double proc_ms = static_cast<double>(runtime::mono_ns() - recv_mono_ns) * 1e-6;
    m.latency_ms = capture_to_recv_ms + proc_ms;
    m.stamp_ns = dds::now_ns();
    if (!path_w_.write(m) && faults_.first_of_burst(Fault::kWrite, now_s))
      ctx_.log().warn("{}: write failed ({} errors so far)", path_w_.topic_name(), path_w_.errors());

    ++processed_;
    valid_ += o.valid ? 1u : 0u;
    ++by_status_[static_cast<std::size_t>(o.status)];
    window_.add(proc_ms, m.latency_ms);
    log_status_change(o, im.seq, now_s);
  }

  // Logs transitions between statuses (a gap, losing the path), not every frame. Within
  // fault_log_quiet_s of the previous such line (flicker at a gap edge) a change is only
  // counted; the status it settled on is logged once the quiet time has passed
  // (flush_status), so the log never ends on a stale status.
  void log_status_change(const Observation& o, std::uint32_t seq, double now_s) {
    if (o.status == ObservationStatus::kBadFrame) return;  // logged per burst above
    if (last_status_ && *last_status_ == o.status) return;
    last_status_ = o.status;
    last_status_text_ = o.valid ? fmt::format("path OK (e2 {:.3f} m, e3 {:.3f} rad)", o.e2_m, o.e3_rad)
                                : fmt::format("path invalid, {}: {}", to_string(o.status), o.reason);
    last_status_seq_ = seq;
    ++status_changes_;
    flush_status(now_s);
  }

  void flush_status(double now_s) {
    if (status_changes_ == 0) return;
    if (status_log_s_ && now_s - *status_log_s_ <= cfg_.node.fault_log_quiet_s) return;
    if (status_changes_ == 1)
      ctx_.log().info("frame {}: {}", last_status_seq_, last_status_text_);
    else
      ctx_.log().info("frame {}: {} ({} changes since the last status line)", last_status_seq_,
                      last_status_text_, status_changes_);
    status_log_s_ = now_s;
    status_changes_ = 0;
  }

  void watch_camera(double now_s) {
    if (camera_missing_ || now_s - last_frame_s_ <= cfg_.node.frame_timeout_s) return;
    camera_missing_ = true;
    ctx_.log().warn("{}: no frame for {} s{}", image_r_.topic_name(), cfg_.node.frame_timeout_s,
                    processed_ == 0 ? " since start" : "");
  }

  void log_stats() {
    const Window& w = window_;
    ctx_.log().info(
        "stats: {} frames ({} processed, {} skipped or lost, {} bad, {} errors in total); processing mean "
        "{:.2f} max {:.2f} ms, latency max {:.1f} ms",
        w.frames, processed_, skipped_, faults_.count(Fault::kBadFrame), faults_.count(Fault::kException),
        w.frames > 0 ? w.proc_sum_ms / static_cast<double>(w.frames) : 0.0, w.proc_max_ms, w.latency_max_ms);
    window_ = Window{};
  }

  runtime::Context& ctx_;
  const Config& cfg_;
  VisionConfig core_cfg_;
  VisionPipeline pipeline_;
  FaultLog faults_;
  dds::Reader<ImageMsg> image_r_;
  dds::Reader<StateMsg> state_r_;
  dds::Reader<MissionMsg> mission_r_;
  dds::Reader<EventMsg> event_r_;
  dds::Writer<PathMsg> path_w_;
  dds::Reader<ImageMsg> arrivals_r_;
  dds::Writer<FeedbackMsg> feedback_w_;
  std::map<dds_instance_handle_t, Arrivals> arrivals_;  // per camera writer, this window
  double next_feedback_s_{0.0};
  std::int64_t feedback_start_ns_{0};
  dds::WaitSet ws_;
  dds::Owned<ImageMsg> frame_;
  std::int64_t prev_drain_ns_;

  TagTable tags_;
  std::optional<std::int64_t> mission_stamp_ns_;
  std::string mission_name_;
  std::optional<std::pair<std::int64_t, std::uint32_t>> start_;  // (stamp_ns, trial_index) of the last start
  double camera_distance_m_{0.0};
  std::optional<std::int64_t> state_recv_ns_;
  std::optional<bool> distance_known_;                       // as last logged
  std::map<dds_instance_handle_t, std::uint32_t> last_seq_;  // per camera writer
  std::optional<ObservationStatus> last_status_;
  double last_frame_s_{0.0};
  bool camera_missing_{false};
  double next_stats_s_{0.0};
  Window window_;
  std::uint64_t processed_{0};
  std::uint64_t skipped_{0};
  std::uint64_t valid_{0};
  static constexpr std::size_t kStatuses = static_cast<std::size_t>(ObservationStatus::kNoCameraDistance) + 1;
  std::array<std::uint64_t, kStatuses> by_status_{};
  std::string last_status_text_;  // what flush_status() logs
  std::uint32_t last_status_seq_{0};
  std::uint64_t status_changes_{0};  // since the last status line
  std::optional<double> status_log_s_;
};

}  // namespace

int run(runtime::Context& ctx, const Config& cfg) {
  const VisionConfig core = core_config(cfg);
  VisionNode node(ctx, cfg, core);
  ctx.ready();
  return node.spin();
}

}  // namespace cohelm::vision
