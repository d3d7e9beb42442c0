// The vision node fed by the real simulator: `vehicle_io --backend sim` renders and
// publishes camera/image (30 Hz), vehicle/state and the latched mission/path; this test
// drives the vehicle along u_path's first straight and through gap A with control/command
// and compares vision/path with sim/truth matched by time (a frame's stamp is the stamp of
// the simulation step it was rendered at, which is also a sim/truth stamp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <random>

#include "tests/integration/vision/vision_it.hpp"

using namespace cohelm;
using namespace cohelm::vision_it;

namespace {

constexpr double kDeg = geometry::kPi / 180.0;
constexpr double kEdgeBandM = 0.05;  // arc length around gap edges and path ends where either answer is right
constexpr double kDriveS = 13.0;     // from the start through gap A (s 1.6-1.9) at 0.2 m/s
constexpr double kSettleS = 2.0;     // start-up failsafe (1 s) and ramp-in before the analysis window
constexpr double kMatchNs = 6e6;     // a frame matches the truth sample nearest its stamp within this

using Truth = cohelm_sim_SimTruth;

// control/command at 50 Hz: forward 0.2 m/s, with a slow lateral and yaw weave that keeps
// e2 within ~0.2 m and e3 within ~17 deg of the straight.
class Driver {
 public:
  explicit Driver(const dds::Participant& pp)
      : w_(pp, std::string(dds::topics::kControlCommand), dds::Profile::Command, dds::QosConfig{}) {}
  ~Driver() { stop(); }
  bool wait_matched(double timeout_s) {
    const double end = mono_s() + timeout_s;
    while (w_.matched() == 0 && mono_s() < end) sleep_s(0.01);
    return w_.matched() > 0;
  }
  void start() {
    t_ = std::thread([this] {
      const double t0 = mono_s();
      cohelm_control_VelocityCommand c{};
      c.depth_m = -1.0;
      c.mode = cohelm_control_MODE_MC;
      while (!stop_.load()) {
        const double t = mono_s() - t0;
        c.stamp_ns = dds::now_ns();
        ++c.seq;
        c.v_xi_m_s = 0.2;
        c.v_eta_m_s = 0.04 * std::sin(0.9 * t);
        c.omega_rad_s = 0.2 * std::cos(0.7 * t);
        w_.write(c);
        sleep_s(0.02);
      }
    });
  }
  void stop() {
    stop_.store(true);
    if (t_.joinable()) t_.join();
  }

 private:
  dds::Writer<cohelm_control_VelocityCommand> w_;
  std::atomic<bool> stop_{false};
  std::thread t_;
};

// The truth sample nearest a stamp, or nullptr when none is within kMatchNs.
const Truth* nearest(const std::vector<Truth>& by_stamp, std::int64_t stamp_ns) {
  auto it = std::lower_bound(by_stamp.begin(), by_stamp.end(), stamp_ns,
                             [](const Truth& t, std::int64_t s) { return t.stamp_ns < s; });
  const Truth* best = nullptr;
  if (it != by_stamp.end()) best = &*it;
  if (it != by_stamp.begin()) {
    const Truth* prev = &*std::prev(it);
    if (best == nullptr || stamp_ns - prev->stamp_ns < best->stamp_ns - stamp_ns) best = prev;
  }
  if (best == nullptr || std::abs(static_cast<double>(best->stamp_ns - stamp_ns)) > kMatchNs) return nullptr;
  return best;
}

}  // namespace

TEST(VisionSim, ObservationsMatchSimTruthAtTheCameraRate) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Sampler<Truth> truth(pp, dds::topics::kSimTruth);
  PathRecorder rec(pp);
  Driver drive(pp);
  dds::Writer<cohelm_camera_CameraImage> intruder(pp, std::string(dds::topics::kCameraImage),
                                                  dds::Profile::Sensor, {});
  auto vio = std::make_unique<cohelm::testing::Process>(
      "vehicle_io", std::vector<std::string>{cohelm::testing::bin("vehicle_io"), "--backend", "sim", "--set",
                                             "rates.stats_period_s=0"});
  ASSERT_TRUE(vio->wait_ready(std::chrono::seconds(20)));
  auto vis = start_vision();
  ASSERT_TRUE(drive.wait_matched(10.0));
  ASSERT_TRUE(rec.wait_matched(10.0));
  const double t0 = mono_s();
  drive.start();

  // Corrupt JPEGs from a second camera writer in the middle of the run: the vehicle's next
  // frames must be processed as before. (A frame can be replaced in the node's keep-last-1
  // reader before it is taken, so three are sent.)
  sleep_s(4.0);
  std::mt19937 rng(11);
  std::vector<std::uint8_t> junk(4000);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
  junk[0] = 0xFF;
  junk[1] = 0xD8;  // a JPEG start, then garbage
  double junk_s = 0.0;
  for (std::uint32_t i = 1; i <= 3; ++i) {
    cohelm_camera_CameraImage im{};
    im.stamp_ns = dds::now_ns();
    im.seq = i;
    im.encoding = cohelm_camera_ENCODING_JPEG;
    im.width = 640;
    im.height = 480;
    im.fx_px = im.fy_px = 381.0;
    im.cx_px = 319.5;
    im.cy_px = 239.5;
    im.data._buffer = junk.data();
    im.data._length = im.data._maximum = static_cast<std::uint32_t>(junk.size());
    EXPECT_TRUE(intruder.write(im));
    junk_s = mono_s();
    sleep_s(0.2);
  }
  sleep_s(kDriveS - (mono_s() - t0));
  drive.stop();
  EXPECT_TRUE(vis->running());
  EXPECT_TRUE(vio->running());
  const int vis_rc = vis->stop();
  const auto totals = totals_of(vis->output());
  vio->stop();

  std::vector<Truth> tr = truth.all();
  std::sort(tr.begin(), tr.end(), [](const Truth& a, const Truth& b) { return a.stamp_ns < b.stamp_ns; });
  ASSERT_GT(tr.size(), 1000u) << "sim/truth at 100 Hz";
  const scenario::Scenario& sc = u_path();

  std::vector<Obs> obs;  // the vehicle's frames in the analysis window
  std::size_t bad = 0;
  for (const Obs& o : rec.since(t0 + kSettleS)) {
    if (o.status == cohelm_perception_OBS_BAD_FRAME) {
      ++bad;
      continue;
    }
    obs.push_back(o);
  }
  ASSERT_GT(obs.size(), 200u);
  const Obs& first = obs.front();
  const Obs& last = obs.back();
  const double frames = static_cast<double>(last.frame_seq - first.frame_seq) + 1.0;
  const double camera_hz =
      (frames - 1.0) / (static_cast<double>(last.frame_stamp_ns - first.frame_stamp_ns) * 1e-9);
  const double obs_hz = static_cast<double>(obs.size() - 1) / (last.recv_s - first.recv_s);

  std::vector<double> d2, d3, latency;
  double max2 = 0.0, max3 = 0.0, e2_span = 0.0, e3_span = 0.0, s_max = 0.0;
  int unmatched = 0, exact = 0, path = 0, path_valid = 0, gap = 0, gap_valid = 0;
  for (const Obs& o : obs) {
    latency.push_back(o.latency_ms);
    const Truth* t = nearest(tr, o.frame_stamp_ns);
    if (t == nullptr) {
      ++unmatched;
      continue;
    }
    exact += t->stamp_ns == o.frame_stamp_ns ? 1 : 0;
    s_max = std::max(s_max, t->s_m);
    if (o.valid) {
      d2.push_back(o.e2_m - t->e2_m);
      d3.push_back(geometry::wrap_pi(o.e3_rad - t->e3_rad));
      max2 = std::max(max2, std::abs(d2.back()));
      max3 = std::max(max3, std::abs(d3.back()));
      e2_span = std::max(e2_span, std::abs(t->e2_m));
      e3_span = std::max(e3_span, std::abs(t->e3_rad));
    }
    if (edge_distance(sc, t->s_m) < kEdgeBandM) continue;
    if (t->in_gap) {
      ++gap;
      gap_valid += o.valid ? 1 : 0;
    } else {
      ++path;
      path_valid += o.valid ? 1 : 0;
    }
  }
  // The first vehicle frame after the corrupt ones was processed without delay.
  double after_junk_s = 1e9;
  for (const Obs& o : obs)
    if (o.recv_s > junk_s) {
      after_junk_s = o.recv_s - junk_s;
      break;
    }
  std::sort(latency.begin(), latency.end());
  std::printf(
      "sim drive to s %.2f m: camera %.2f Hz, observations %.2f Hz, %zu of %.0f frames processed; %zu valid: "
      "e2 RMS "
      "%.2f mm (max %.2f, |e2| up to %.0f mm), e3 RMS %.3f deg (max %.3f, |e3| up to %.1f deg); path frames "
      "valid "
      "%d/%d, gap frames valid %d/%d; truth matched exactly %d, unmatched %d; latency median %.1f ms, max "
      "%.1f "
      "ms; %zu bad frame observations\n",
      s_max, camera_hz, obs_hz, obs.size(), frames, d2.size(), 1e3 * rms(d2), 1e3 * max2, 1e3 * e2_span,
      rms(d3) / kDeg, max3 / kDeg, e3_span / kDeg, path_valid, path, gap_valid, gap, exact, unmatched,
      latency[latency.size() / 2], latency.back(), bad);

  // Rate: one observation per camera frame, at the camera's 30 Hz.
  EXPECT_NEAR(camera_hz, 30.0, 1.5);
  EXPECT_NEAR(obs_hz, camera_hz, 1.5);
  EXPECT_GE(static_cast<double>(obs.size()), 0.95 * frames) << "frames skipped";
  // Accuracy against the truth (the core's requirement: 1 cm, 1 deg).
  EXPECT_LE(unmatched, static_cast<int>(obs.size() / 50));
  EXPECT_LT(rms(d2), 0.01);
  EXPECT_LT(rms(d3), 1.0 * kDeg);
  EXPECT_GT(e2_span, 0.05) << "the drive should exercise e2";
  EXPECT_GT(e3_span, 8.0 * kDeg) << "the drive should exercise e3";
  // Valid on the tape, invalid in the gap.
  ASSERT_GT(s_max, 1.95) << "the vehicle should have passed gap A";
  ASSERT_GT(gap, 20);
  EXPECT_EQ(gap_valid, 0);
  EXPECT_GE(path_valid, 0.99 * path);
  EXPECT_LT(latency[latency.size() / 2], 60.0);
  // The corrupt frames: counted, never a crash, and the stream went on.
  EXPECT_EQ(vis_rc, 0);
  ASSERT_TRUE(totals);
  EXPECT_GE(totals->bad, 1u);
  EXPECT_EQ(totals->bad, bad);
  EXPECT_EQ(totals->errors, 0u);
  EXPECT_LT(after_junk_s, 0.1);
}

// vehicle_io killed and started again: vision warns once that frames stopped, picks up the
// new camera (its seq starts again at 1: no frames counted as skipped for that) and the
// re-latched map, and measures again. (At the start pose the reference point is at the
// tape's end, NO_PATH, so the vehicle is driven off it, before and after the restart.)
TEST(VisionSim, AKilledAndRestartedVehicleIoIsPickedUpAgain) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  PathRecorder rec(pp);
  Driver drive(pp);
  const std::vector<std::string> argv{cohelm::testing::bin("vehicle_io"), "--backend", "sim", "--set",
                                      "rates.stats_period_s=0"};
  auto vio = std::make_unique<cohelm::testing::Process>("vehicle_io", argv);
  ASSERT_TRUE(vio->wait_ready(std::chrono::seconds(20)));
  auto vis = start_vision();
  ASSERT_TRUE(rec.wait_matched(10.0));
  ASSERT_TRUE(drive.wait_matched(10.0));
  drive.start();
  auto valid_since = [&](double t_s) {
    const double end = mono_s() + 10.0;
    while (mono_s() < end) {
      for (const Obs& o : rec.since(t_s))
        if (o.valid) return true;
      sleep_s(0.05);
    }
    return false;
  };
  ASSERT_TRUE(valid_since(mono_s()));

  vio->signal(SIGKILL);
  vio->stop();
  ASSERT_TRUE(vis->wait_for("camera/image: no frame for", std::chrono::seconds(5)));
  const double t_restart = mono_s();
  vio = std::make_unique<cohelm::testing::Process>("vehicle_io", argv);
  ASSERT_TRUE(vio->wait_ready(std::chrono::seconds(20)));
  ASSERT_TRUE(valid_since(t_restart)) << "no valid observation after the restart";
  sleep_s(1.0);
  const std::vector<Obs> after = rec.since(t_restart);
  ASSERT_FALSE(after.empty());
  EXPECT_LT(after.front().frame_seq, 10u) << "the new camera's first frames";

  drive.stop();
  EXPECT_TRUE(vis->running());
  EXPECT_EQ(vis->stop(), 0);
  vio->stop();
  const std::string out = vis->output();
  const auto totals = totals_of(out);
  ASSERT_TRUE(totals);
  std::printf("restart: %zu observations after it, first frame seq %u; totals %llu processed, %llu skipped\n",
              after.size(), after.front().frame_seq, static_cast<unsigned long long>(totals->processed),
              static_cast<unsigned long long>(totals->skipped));
  EXPECT_LE(totals->skipped, 3u) << "a new writer's seq is not a gap in the old one's";
  EXPECT_EQ(count_lines(out, "camera/image: no frame for"), 1u);
  EXPECT_EQ(count_lines(out, "camera/image: frames again after"), 1u);
  EXPECT_EQ(count_lines(out, "mission/path 'u_path'"), 2u) << "the re-latched map of the new process";
  EXPECT_EQ(count_lines(out, "frame seq of one writer went"), 0u);
}
