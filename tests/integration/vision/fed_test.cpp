// The vision node over real DDS, fed by this process: frames of the simulator's renderer
// over the u_path scenario, JPEG-coded, published on camera/image with vehicle/state,
// mission/path and trial/event, and vision/path compared with the truth of each frame's
// pose. Frames go in lockstep (publish, wait for that frame's observation) unless a test
// wants the node to fall behind.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "services/vehicle_io/core/render/renderer.hpp"
#include "services/vision/core/tape_detector.hpp"
#include "tests/integration/vision/vision_it.hpp"

using namespace cohelm;
using namespace cohelm::vision_it;

namespace {

constexpr double kDeg = geometry::kPi / 180.0;
constexpr double kH = 0.65;  // camera below the surface, m (not the sim's 0.7: h must come from the state)
constexpr double kEdgeBandM =
    0.05;                       // arc length around gap edges where either answer is right (unit tests' band)
constexpr double kWaitS = 3.0;  // longest wait for one frame's observation
constexpr double kStateTimeoutS = 0.5;  // deploy/config/vision.yaml vision.state_timeout_s

// A camera with an off-centre principal point and an optical centre off the vehicle
// origin, so that a swapped or dropped intrinsic or offset shows in e2 / e3.
geometry::CameraModel test_camera() {
  geometry::CameraModel c = geometry::CameraModel::from_fov(640, 480, 80.0 * kDeg, {0.06, -0.03});
  c.cx_px += 9.0;
  c.cy_px -= 6.0;
  return c;
}

class Feed {
 public:
  explicit Feed(const dds::Participant& pp)
      : cam_(test_camera()),
        renderer_(u_path(), cam_, vehicle_io::RenderOptions{}),
        image_w_(pp, std::string(dds::topics::kCameraImage), dds::Profile::Sensor, {}),
        state_w_(pp, std::string(dds::topics::kVehicleState), dds::Profile::Sensor, {}),
        mission_w_(pp, std::string(dds::topics::kMissionPath), dds::Profile::Latched, {}),
        event_w_(pp, std::string(dds::topics::kTrialEvent), dds::Profile::Latched, {}),
        state_thread_([this] { state_loop(); }) {}
  ~Feed() {
    stop_.store(true);
    state_thread_.join();
  }
  Feed(const Feed&) = delete;
  Feed& operator=(const Feed&) = delete;

  const geometry::CameraModel& camera() const { return cam_; }

  bool wait_matched(double timeout_s) {
    const double end = mono_s() + timeout_s;
    while (mono_s() < end) {
      if (image_w_.matched() > 0 && state_w_.matched() > 0 && mission_w_.matched() > 0 &&
          event_w_.matched() > 0)
        return true;
      sleep_s(0.01);
    }
    return false;
  }

  std::vector<std::uint8_t> jpeg(const geometry::Pose2& q, double h_m, std::uint64_t seed,
                                 cv::Mat* bgr = nullptr) {
    cv::Mat img;
    renderer_.render(q, h_m, seed, img);
    std::vector<std::uint8_t> out;
    EXPECT_TRUE(vehicle_io::encode_jpeg(img, 85, out));
    if (bgr != nullptr) *bgr = img;
    return out;
  }

  /// Publishes bytes as the next frame (stamped now) with the test camera, or the given
  /// header fields; returns its seq.
  std::uint32_t send(std::vector<std::uint8_t> bytes,
                     cohelm_camera_Encoding enc = cohelm_camera_ENCODING_JPEG,
                     std::optional<geometry::CameraModel> cam = std::nullopt) {
    const geometry::CameraModel& c = cam ? *cam : cam_;
    cohelm_camera_CameraImage im{};
    im.stamp_ns = dds::now_ns();
    im.seq = ++seq_;
    im.encoding = enc;
    im.width = static_cast<std::uint16_t>(c.width_px);
    im.height = static_cast<std::uint16_t>(c.height_px);
    im.fx_px = c.fx_px;
    im.fy_px = c.fy_px;
    im.cx_px = c.cx_px;
    im.cy_px = c.cy_px;
    im.offset_xi_m = c.offset_body_m.x;
    im.offset_eta_m = c.offset_body_m.y;
    im.data._buffer = bytes.data();
    im.data._length = im.data._maximum = static_cast<std::uint32_t>(bytes.size());
    EXPECT_TRUE(image_w_.write(im));
    return im.seq;
  }

  /// vehicle/state at 50 Hz with this camera distance (NaN allowed); nullopt: none.
  void state(std::optional<double> h_m) {
    std::lock_guard<std::mutex> l(m_);
    state_h_ = h_m;
  }

  void mission(std::int64_t stamp_ns, const scenario::Scenario& sc = u_path()) {
    cohelm_mission_PathMap m = path_map(sc, storage_, stamp_ns);
    EXPECT_TRUE(mission_w_.write(m));
  }

  void trial_start(std::uint32_t index, std::int64_t stamp_ns) {
    cohelm_mission_TrialEvent e{};
    e.stamp_ns = stamp_ns;
    e.kind = cohelm_mission_EVENT_TRIAL_START;
    e.trial_index = index;
    e.participant = -1;
    EXPECT_TRUE(event_w_.write(e));
  }

 private:
  void state_loop() {
    while (!stop_.load()) {
      std::optional<double> h;
      {
        std::lock_guard<std::mutex> l(m_);
        h = state_h_;
      }
      if (h) {
        cohelm_vehicle_VehicleState s{};
        s.stamp_ns = dds::now_ns();
        s.depth_m = 0.75;
        s.camera_distance_m = *h;
        s.armed = true;
        s.battery_v = 15.5;
        state_w_.write(s);
      }
      sleep_s(0.02);
    }
  }

  geometry::CameraModel cam_;
  vehicle_io::SurfaceRenderer renderer_;
  dds::Writer<cohelm_camera_CameraImage> image_w_;
  dds::Writer<cohelm_vehicle_VehicleState> state_w_;
  dds::Writer<cohelm_mission_PathMap> mission_w_;
  dds::Writer<cohelm_mission_TrialEvent> event_w_;
  MissionStorage storage_;
  std::uint32_t seq_{0};
  std::mutex m_;
  std::optional<double> state_h_;
  std::atomic<bool> stop_{false};
  std::thread state_thread_;
};

// A node, its bus and the helpers every test here needs.
struct Rig {
  dds::Participant pp{dds::resolve_domain(std::nullopt)};
  Feed feed{pp};
  PathRecorder rec{pp};
  std::unique_ptr<cohelm::testing::Process> node;
  std::uint64_t seed{1};

  explicit Rig(const std::vector<std::string>& sets = {}, bool with_state = true) {
    node = start_vision(sets);
    EXPECT_TRUE(feed.wait_matched(10.0));
    EXPECT_TRUE(rec.wait_matched(10.0));
    feed.mission(dds::now_ns());
    if (with_state) feed.state(kH);
    sleep_s(0.3);  // the latched map and the first states arrive
  }

  geometry::Pose2 pose(double s, double e2, double e3) const {
    return pose_for(u_path().path, s, e2, e3, feed.camera().offset_body_m);
  }
  scenario::Truth truth(const geometry::Pose2& q, double s) const {
    return u_path().truth(reference_pose(q, feed.camera().offset_body_m), s);
  }
  /// One frame in lockstep; nullopt if its observation did not come.
  std::optional<Obs> look(const geometry::Pose2& q) { return look_bytes(feed.jpeg(q, kH, seed++)); }
  std::optional<Obs> look_bytes(std::vector<std::uint8_t> bytes,
                                cohelm_camera_Encoding enc = cohelm_camera_ENCODING_JPEG,
                                std::optional<geometry::CameraModel> cam = std::nullopt) {
    const std::uint32_t seq = feed.send(std::move(bytes), enc, cam);
    return rec.wait_seq(seq, kWaitS);
  }
  /// Drives along s0 -> s1 on the path (e2 5 cm, straight heading); the last observation.
  std::optional<Obs> drive(double s0, double s1) {
    std::optional<Obs> o;
    for (double s = s0; s <= s1; s += 0.015) o = look(pose(s, 0.05, 0.0));
    return o;
  }
  Totals stop() {
    EXPECT_EQ(node->stop(), 0);
    const auto t = totals_of(node->output());
    EXPECT_TRUE(t.has_value()) << "no totals line";
    return t.value_or(Totals{});
  }
};

}  // namespace

// Along the whole path: e2, e3 against the truth of each frame's pose, gaps invalid, the
// arcs' curvature from the tags of mission/path, the frame's stamp and seq echoed.
TEST(VisionFed, DriveAlongTheUPathMatchesTheTruth) {
  Rig rig;
  const scenario::Scenario& sc = u_path();
  std::vector<double> d2, d3;
  double max2 = 0.0, max3 = 0.0;
  std::size_t received = 0;
  int missing = 0, path = 0, path_valid = 0, gap = 0, gap_valid = 0, arc = 0, arc_ok = 0;
  std::vector<std::int32_t> applied;  // last_tag_id each time it changes
  std::vector<double> latency;
  for (double s = 0.05; s < sc.goal_s_m; s += 0.015) {
    const double e2 = 0.15 * std::sin(2.1 * s);
    const double e3 = 20.0 * kDeg * std::sin(1.3 * s + 0.5);
    const geometry::Pose2 q = rig.pose(s, e2, e3);
    const scenario::Truth tr = rig.truth(q, s);
    const std::int64_t before_ns = dds::now_ns();
    const std::optional<Obs> o = rig.look(q);
    if (!o) {
      ++missing;
      continue;
    }
    ++received;
    EXPECT_GE(o->frame_stamp_ns, before_ns);
    EXPECT_GE(o->stamp_ns, o->frame_stamp_ns);
    latency.push_back(o->latency_ms);
    if (o->valid) {
      EXPECT_EQ(o->status, cohelm_perception_OBS_OK);
      d2.push_back(o->e2_m - tr.e2_m);
      d3.push_back(geometry::wrap_pi(o->e3_rad - tr.e3_rad));
      max2 = std::max(max2, std::abs(d2.back()));
      max3 = std::max(max3, std::abs(d3.back()));
    } else {
      EXPECT_EQ(o->e2_m, 0.0);
      EXPECT_EQ(o->e3_rad, 0.0);
    }
    if (applied.empty() || applied.back() != o->last_tag_id) applied.push_back(o->last_tag_id);
    if (edge_distance(sc, tr.s_m) < kEdgeBandM) continue;
    if (tr.in_gap) {
      ++gap;
      gap_valid += o->valid ? 1 : 0;
      if (o->valid) ADD_FAILURE() << "valid in a gap at s " << tr.s_m;
    } else {
      ++path;
      path_valid += o->valid ? 1 : 0;
    }
    const geometry::Segment& sg = sc.path.segments()[tr.segment];
    const bool inner = tr.s_m - sg.s0_m > kEdgeBandM && sg.s0_m + sg.length_m - tr.s_m > kEdgeBandM;
    if (o->valid && tr.rho_1_m != 0.0 && inner) {
      ++arc;
      arc_ok += (o->rho_from_tag && std::abs(o->rho_1_m - tr.rho_1_m) < 1e-6) ? 1 : 0;
    }
  }
  std::sort(latency.begin(), latency.end());
  const double lat_med = latency.empty() ? 0.0 : latency[latency.size() / 2];
  const double lat_max = latency.empty() ? 0.0 : latency.back();
  std::printf(
      "fed u_path drive: %zu valid, e2 RMS %.2f mm (max %.2f), e3 RMS %.3f deg (max %.3f); path frames valid "
      "%d/%d, gap frames valid %d/%d, arc frames with the tag's curvature %d/%d; missing %d; latency median "
      "%.1f ms, max %.1f ms\n",
      d2.size(), 1e3 * rms(d2), 1e3 * max2, rms(d3) / kDeg, max3 / kDeg, path_valid, path, gap_valid, gap,
      arc_ok, arc, missing, lat_med, lat_max);
  EXPECT_LE(missing, 3) << "observations that never came (best-effort frames lost on loopback)";
  EXPECT_LT(rms(d2), 0.01);
  EXPECT_LT(rms(d3), 1.0 * kDeg);
  // The core's figures on the same renderer (services/vision/README.md): 0.12 mm, 0.18 deg.
  EXPECT_LT(rms(d2), 0.002);
  EXPECT_LT(rms(d3), 0.4 * kDeg);
  ASSERT_GT(path, 450);
  ASSERT_GE(gap, 36);  // measured 40: 3 gaps of 0.3 m less the bands, 1.5 cm apart
  EXPECT_GE(path_valid, 0.99 * path);
  EXPECT_EQ(gap_valid, 0);
  ASSERT_GT(arc, 100);
  EXPECT_EQ(arc_ok, arc) << "every inner arc frame carries the passed tag's curvature_1_m";
  EXPECT_EQ(applied, (std::vector<std::int32_t>{-1, 0, 1, 2, 3})) << "tags applied in path order";
  EXPECT_GT(lat_med, 0.0);
  EXPECT_LT(lat_med, 50.0);

  const Totals t = rig.stop();
  EXPECT_EQ(t.bad, 0u);
  EXPECT_EQ(t.errors, 0u);
  EXPECT_EQ(t.processed, received);
  EXPECT_EQ(t.valid, d2.size());
}

// h comes from vehicle/state while it is fresh; missing, stale or non-finite -> the
// frames report NO_CAMERA_DISTANCE, and the node carries on when states return.
TEST(VisionFed, CameraDistanceComesFromFreshVehicleState) {
  Rig rig({}, /*with_state=*/false);
  const geometry::Pose2 q = rig.pose(1.0, 0.08, 10.0 * kDeg);
  const double e2_true = rig.truth(q, 1.0).e2_m;

  auto o = rig.look(q);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->status, cohelm_perception_OBS_NO_CAMERA_DISTANCE) << "no vehicle/state yet";
  EXPECT_FALSE(o->valid);

  rig.feed.state(kH);
  sleep_s(0.2);
  o = rig.look(q);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->valid);
  EXPECT_NEAR(o->e2_m, e2_true, 0.002);

  // A wrong distance scales e2 (a lateral offset measured in pixels): h is really used.
  // (1.15: the tape then looks 15 % wide, inside tape.width_tol.)
  rig.feed.state(1.15 * kH);
  sleep_s(0.2);
  o = rig.look(q);
  ASSERT_TRUE(o);
  ASSERT_TRUE(o->valid) << o->status;
  EXPECT_NEAR(o->e2_m / e2_true, 1.15, 0.02);

  // Stale: the first frame after the last state that reports NO_CAMERA_DISTANCE.
  rig.feed.state(kH);
  sleep_s(0.2);
  rig.feed.state(std::nullopt);
  const double t_stop = mono_s();
  double t_unknown = -1.0;
  while (mono_s() - t_stop < 2.0) {
    o = rig.look(q);
    ASSERT_TRUE(o);
    if (o->status == cohelm_perception_OBS_NO_CAMERA_DISTANCE) {
      t_unknown = o->recv_s - t_stop;
      break;
    }
    EXPECT_TRUE(o->valid);
    sleep_s(0.02);
  }
  std::printf("camera distance unknown %.3f s after the last vehicle/state (timeout %.1f s)\n", t_unknown,
              kStateTimeoutS);
  EXPECT_GE(t_unknown, kStateTimeoutS - 0.05);  // the feeder period and one drain interval
  EXPECT_LE(t_unknown, kStateTimeoutS + 0.15);

  // Non-finite distances are dropped: they do not refresh the state either.
  rig.feed.state(std::numeric_limits<double>::quiet_NaN());
  sleep_s(kStateTimeoutS + 0.3);
  o = rig.look(q);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->status, cohelm_perception_OBS_NO_CAMERA_DISTANCE);

  rig.feed.state(kH);
  sleep_s(0.2);
  o = rig.look(q);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->valid);

  const Totals t = rig.stop();
  const std::string out = rig.node->output();
  EXPECT_EQ(count_lines(out, "non-finite camera_distance_m"), 1u) << "one line for the burst";
  EXPECT_GE(count_lines(out, "camera distance unknown"), 2u);
  EXPECT_EQ(t.no_distance, 3u);
  EXPECT_EQ(t.bad, 0u);
}

// Corrupt and inconsistent frames: each gives a BAD_FRAME observation of its own seq, is
// counted, logged once per burst, and the next good frame is measured as usual.
TEST(VisionFed, BadFramesAreCountedAndDoNotStopTheNode) {
  Rig rig;
  const geometry::Pose2 q = rig.pose(0.8, -0.1, -15.0 * kDeg);
  const double e2_true = rig.truth(q, 0.8).e2_m;
  cv::Mat bgr;
  const std::vector<std::uint8_t> good = rig.feed.jpeg(q, kH, 5, &bgr);
  auto ok = rig.look_bytes(good);
  ASSERT_TRUE(ok);
  ASSERT_TRUE(ok->valid);
  EXPECT_NEAR(ok->e2_m, e2_true, 0.002);

  std::mt19937 rng(3);
  std::vector<std::uint8_t> noise(5000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  const std::vector<std::uint8_t> raw(bgr.data, bgr.data + bgr.total() * bgr.elemSize());
  geometry::CameraModel no_focal = rig.feed.camera();
  no_focal.fx_px = 0.0;
  geometry::CameraModel half = rig.feed.camera();
  half.width_px /= 2;
  half.height_px /= 2;

  struct Bad {
    const char* what;
    std::vector<std::uint8_t> bytes;
    cohelm_camera_Encoding enc;
    std::optional<geometry::CameraModel> cam;
  };
  const std::vector<Bad> bad{
      {"truncated JPEG",
       std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<long>(good.size() / 2)),
       cohelm_camera_ENCODING_JPEG, std::nullopt},
      {"random bytes", noise, cohelm_camera_ENCODING_JPEG, std::nullopt},
      {"no bytes", {}, cohelm_camera_ENCODING_JPEG, std::nullopt},
      {"BGR8 one byte short", std::vector<std::uint8_t>(raw.begin(), raw.end() - 1),
       cohelm_camera_ENCODING_BGR8, std::nullopt},
      {"JPEG declared at half size", good, cohelm_camera_ENCODING_JPEG, half},
      {"zero focal length", good, cohelm_camera_ENCODING_JPEG, no_focal},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.what);
    const auto o = rig.look_bytes(b.bytes, b.enc, b.cam);
    ASSERT_TRUE(o) << "no observation for a bad frame";
    EXPECT_FALSE(o->valid);
    EXPECT_EQ(o->status, cohelm_perception_OBS_BAD_FRAME);
    EXPECT_EQ(o->e2_m, 0.0);
    EXPECT_TRUE(rig.node->running());
  }
  // The next good frames, JPEG and raw BGR8: measured as before.
  ok = rig.look_bytes(good);
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->valid);
  EXPECT_NEAR(ok->e2_m, e2_true, 0.002);
  ok = rig.look_bytes(raw, cohelm_camera_ENCODING_BGR8);
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->valid);
  EXPECT_NEAR(ok->e2_m, e2_true, 0.002);

  // A second burst after the quiet time (vision.fault_log_quiet_s = 1 s) is logged again.
  sleep_s(1.2);
  const auto o = rig.look_bytes(noise);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->status, cohelm_perception_OBS_BAD_FRAME);

  const Totals t = rig.stop();
  const std::string out = rig.node->output();
  EXPECT_EQ(t.bad, bad.size() + 1);
  EXPECT_EQ(t.errors, 0u);
  EXPECT_EQ(t.processed, bad.size() + 4);
  EXPECT_EQ(count_lines(out, "bad frame "), 2u) << "once per burst";
}

// Frames faster than the node can take them: it measures the newest, never an old one,
// and every frame is either processed or counted as skipped.
TEST(VisionFed, FallingBehindProcessesTheNewestFrameAndCountsTheSkipped) {
  Rig rig;
  std::vector<std::vector<std::uint8_t>> frames;
  for (int i = 0; i < 4; ++i)
    frames.push_back(rig.feed.jpeg(rig.pose(2.0 + 0.01 * i, 0.0, 0.0), kH, 10u + static_cast<unsigned>(i)));
  ASSERT_TRUE(rig.look_bytes(frames[0]));  // seq 1: the node's first frame
  constexpr std::uint32_t kBurst = 60;
  const double t0 = mono_s();
  for (std::uint32_t i = 0; i < kBurst; ++i) rig.feed.send(frames[i % frames.size()]);
  const double burst_s = mono_s() - t0;
  sleep_s(0.5);
  const auto last = rig.look_bytes(frames[0]);  // seq kBurst + 2
  ASSERT_TRUE(last);
  const std::uint32_t last_seq = kBurst + 2;
  EXPECT_EQ(last->frame_seq, last_seq);

  const std::vector<Obs> all = rig.rec.all();
  std::uint32_t prev = 0;
  for (const Obs& o : all) {
    EXPECT_GT(o.frame_seq, prev) << "observations in frame order, none twice";
    prev = o.frame_seq;
  }
  const Totals t = rig.stop();
  std::printf("burst of %u frames in %.1f ms: %zu observations, node: %llu processed, %llu skipped\n", kBurst,
              1e3 * burst_s, all.size(), static_cast<unsigned long long>(t.processed),
              static_cast<unsigned long long>(t.skipped));
  EXPECT_EQ(t.processed, all.size());
  EXPECT_EQ(t.processed + t.skipped, last_seq) << "every frame processed or counted as skipped";
  EXPECT_GT(t.skipped, 0u);
  EXPECT_LT(all.size(), static_cast<std::size_t>(last_seq));
}

// The curvature state is forgotten on a new mission and on TRIAL_START, not on a
// re-delivery of the same latched sample; a new map's tag table and tape width are used.
TEST(VisionFed, NewMissionAndTrialStartResetTheCurvature) {
  Rig rig;
  const double rho_arc = u_path().tags[0].curvature_after_1_m;
  auto o = rig.drive(2.9, 4.0);  // past tag 0 into the first arc
  ASSERT_TRUE(o);
  ASSERT_TRUE(o->valid);
  EXPECT_EQ(o->last_tag_id, 0);
  EXPECT_TRUE(o->rho_from_tag);
  EXPECT_EQ(o->rho_1_m, rho_arc);
  const geometry::Pose2 in_arc = rig.pose(4.0, 0.05, 0.0);

  const std::int64_t start_ns = dds::now_ns();
  rig.feed.trial_start(1, start_ns);
  sleep_s(0.3);
  o = rig.look(in_arc);
  ASSERT_TRUE(o);
  ASSERT_TRUE(o->valid);
  EXPECT_EQ(o->last_tag_id, -1) << "TRIAL_START forgets the tags";
  EXPECT_FALSE(o->rho_from_tag);
  EXPECT_NEAR(o->rho_1_m, rho_arc, 0.15 * std::abs(rho_arc)) << "the local-fit fallback";

  // The same start again (a latched re-delivery): nothing is forgotten.
  o = rig.drive(2.9, 4.0);
  ASSERT_TRUE(o);
  ASSERT_EQ(o->last_tag_id, 0);
  rig.feed.trial_start(1, start_ns);
  sleep_s(0.3);
  o = rig.look(in_arc);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->last_tag_id, 0);

  // A new map whose tag 0 announces another curvature: reset, then that curvature.
  scenario::Scenario other = u_path();
  other.tags[0].curvature_after_1_m = -1.0;
  rig.feed.mission(dds::now_ns(), other);
  sleep_s(0.3);
  o = rig.look(in_arc);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->last_tag_id, -1) << "a new mission forgets the tags";
  o = rig.drive(2.9, 4.0);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->last_tag_id, 0);
  EXPECT_EQ(o->rho_1_m, -1.0) << "the new map's table is used";

  // The map's tape width replaces tape.tape_width_m: a 8 cm tape is not the 5 cm one drawn.
  scenario::Scenario wide = u_path();
  wide.tape_width_m = 0.08;
  rig.feed.mission(dds::now_ns(), wide);
  sleep_s(0.3);
  o = rig.look(in_arc);
  ASSERT_TRUE(o);
  EXPECT_FALSE(o->valid) << "the map's tape width is used";
  rig.feed.mission(dds::now_ns());
  sleep_s(0.3);
  o = rig.look(in_arc);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->valid);

  rig.stop();
  const std::string out = rig.node->output();
  EXPECT_EQ(count_lines(out, "mission/path 'u_path'"), 4u) << "the first map and the three changed ones";
  EXPECT_EQ(count_lines(out, "tape width 0.08 m; pipeline reset"), 1u);
  EXPECT_EQ(count_lines(out, "trial 1 start: pipeline reset"), 1u);
}

// Keys that contradict each other exit with status 2 naming the key; the deploy file's
// tape colour is the one the deploy scenarios' tape gives.
TEST(VisionFed, ConfigChecks) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"limits.min_width_px=5000", "limits.min_width_px"},
      {"tape.open_px=4", "tape.open_px"},
      {"tape.colour.gray_min=200", "tape.colour.gray_min"},
      {"tape.colour.hue_center_deg=360", "tape.colour.hue_center_deg"},
      {"pipeline.rho_fallback=linear", "pipeline.rho_fallback"},
  };
  for (const auto& [set, key] : cases) {
    SCOPED_TRACE(set);
    const auto [rc, out] =
        cohelm::testing::run("vision " + set, {cohelm::testing::bin("vision"), "--set", set});
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find(key), std::string::npos) << out;
  }
  const YAML::Node y = YAML::LoadFile(cohelm::testing::source_dir() + "/deploy/config/vision.yaml");
  const scenario::Bgr c = u_path().colours.tape;
  const vision::TapeColour want = vision::TapeColour::from_bgr(c.b, c.g, c.r);
  const YAML::Node col = y["tape"]["colour"];
  EXPECT_NEAR(col["hue_center_deg"].as<double>(), want.hue_center_deg, 1e-9);
  EXPECT_NEAR(col["hue_halfwidth_deg"].as<double>(), want.hue_halfwidth_deg, 1e-9);
  EXPECT_EQ(col["sat_min"].as<int>(), want.sat_min);
  EXPECT_EQ(col["val_min"].as<int>(), want.val_min);
  EXPECT_EQ(col["gray_min"].as<int>(), want.gray_min);
  EXPECT_EQ(col["gray_max"].as<int>(), want.gray_max);
}
