// What vehicle_io publishes without being driven: the latched scenario for late joiners,
// camera frames at 30 Hz that decode to the configured size and show the tape where the
// camera model puts it, sim/truth at 100 Hz while the camera runs; and the start-up
// refusals (mavlink backend, contradictory keys, unknown scenario) with exit status 2.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/geometry/camera.hpp"
#include "common/scenario/scenario.hpp"
#include "tests/integration/vehicle_io/vio_test_util.hpp"

using namespace cohelm;
using namespace cohelm::vio_test;
using cohelm::testing::bin;

TEST(VehicleIoStreams, MissionPathReachesALateJoinerWithEveryField) {
  auto vio = start_vehicle_io();
  sleep_s(1.5);  // join well after the one publication
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Reader<cohelm_mission_PathMap> r(pp, std::string(dds::topics::kMissionPath), dds::Profile::Latched,
                                        {});
  dds::Owned<cohelm_mission_PathMap> m;
  bool got = false;
  for (int i = 0; i < 50 && !got; ++i) got = r.wait(std::chrono::milliseconds(100)) && r.take_latest(m);
  ASSERT_TRUE(got) << "no mission/path within 5 s of joining";

  const scenario::Scenario sc = scenario::load_scenario(scenario::find_scenario("u_path"));
  EXPECT_STREQ(m->name, sc.name.c_str());
  EXPECT_STREQ(m->tag_family, sc.tag_family.c_str());
  EXPECT_EQ(m->pool_x_m, sc.pool_x_m);
  EXPECT_EQ(m->pool_y_m, sc.pool_y_m);
  EXPECT_EQ(m->start_x_m, sc.path_start.x);
  EXPECT_EQ(m->start_y_m, sc.path_start.y);
  EXPECT_EQ(m->start_theta_rad, sc.path_start.theta);
  EXPECT_EQ(m->tape_width_m, sc.tape_width_m);
  EXPECT_EQ(m->goal_s_m, sc.goal_s_m);
  EXPECT_GT(m->stamp_ns, 0);
  ASSERT_EQ(m->segments._length, sc.segments.size());
  for (std::size_t i = 0; i < sc.segments.size(); ++i) {
    EXPECT_EQ(m->segments._buffer[i].length_m, sc.segments[i].length_m);
    EXPECT_EQ(m->segments._buffer[i].curvature_1_m, sc.segments[i].curvature_1_m);
  }
  ASSERT_EQ(m->gaps._length, sc.gaps.size());
  for (std::size_t i = 0; i < sc.gaps.size(); ++i) {
    EXPECT_STREQ(m->gaps._buffer[i].label, sc.gaps[i].label.c_str());
    EXPECT_EQ(m->gaps._buffer[i].s_start_m, sc.gaps[i].s_start_m);
    EXPECT_EQ(m->gaps._buffer[i].s_end_m, sc.gaps[i].s_end_m);
  }
  ASSERT_EQ(m->tags._length, sc.tags.size());
  for (std::size_t i = 0; i < sc.tags.size(); ++i) {
    const auto& t = m->tags._buffer[i];
    EXPECT_EQ(t.id, sc.tags[i].id);
    EXPECT_EQ(t.s_m, sc.tags[i].s_m);
    EXPECT_EQ(t.x_m, sc.tags[i].center.x);
    EXPECT_EQ(t.y_m, sc.tags[i].center.y);
    EXPECT_EQ(t.yaw_rad, sc.tags[i].yaw_rad);
    EXPECT_EQ(t.size_m, sc.tags[i].size_m);
    EXPECT_EQ(t.curvature_1_m, sc.tags[i].curvature_after_1_m);
  }
  // u_path's curve tags announce -1/0.7 then 0: the values the vision service relies on.
  EXPECT_NEAR(m->tags._buffer[0].curvature_1_m, -1.0 / 0.7, 1e-6);
  EXPECT_EQ(m->tags._buffer[1].curvature_1_m, 0.0);
  ASSERT_EQ(m->targets._length, sc.targets.size());
  for (std::size_t i = 0; i < sc.targets.size(); ++i) {
    const auto& t = m->targets._buffer[i];
    EXPECT_EQ(t.id, sc.targets[i].id);
    EXPECT_EQ(t.x_m, sc.targets[i].center.x);
    EXPECT_EQ(t.y_m, sc.targets[i].center.y);
    EXPECT_EQ(t.radius_m, sc.targets[i].radius_m);
    EXPECT_EQ(t.slits, sc.targets[i].slits);
  }
}

TEST(VehicleIoStreams, CameraAt30HzDecodesToTheConfiguredSize) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Reader<cohelm_camera_CameraImage> r(pp, std::string(dds::topics::kCameraImage), dds::Profile::Sensor,
                                           {}, true, 64);
  auto vio = start_vehicle_io({"--set", "camera.width_px=320", "--set", "camera.height_px=240", "--set",
                               "camera.hfov_deg=90", "--set", "camera.offset_xi_m=0.12", "--set",
                               "camera.jpeg_quality=70"});
  sleep_s(1.0);
  r.take_each([](const cohelm_camera_CameraImage&, const dds_sample_info_t&) {});  // start clean
  const double t0 = mono_now();
  std::vector<uint32_t> seqs;
  std::vector<int64_t> stamps;
  int bad_decode = 0;
  cv::Mat last;
  cohelm_camera_CameraImage hdr{};
  while (mono_now() - t0 < 4.0) {
    if (!r.wait(std::chrono::milliseconds(50))) continue;
    r.take_each([&](const cohelm_camera_CameraImage& im, const dds_sample_info_t&) {
      seqs.push_back(im.seq);
      stamps.push_back(im.stamp_ns);
      hdr = im;
      hdr.data = {};
      const cv::Mat raw(1, static_cast<int>(im.data._length), CV_8UC1, im.data._buffer);
      cv::Mat img = cv::imdecode(raw, cv::IMREAD_COLOR);
      if (img.empty() || img.cols != 320 || img.rows != 240)
        ++bad_decode;
      else
        last = img;
    });
  }
  ASSERT_GE(stamps.size(), 60u);
  // Rates from the publisher's stamps: this process's own scheduling does not count.
  const double rate =
      static_cast<double>(stamps.size() - 1) / (static_cast<double>(stamps.back() - stamps.front()) * 1e-9);
  std::printf("camera %.2f Hz (%zu frames, seq %u..%u), %d undecodable\n", rate, stamps.size(), seqs.front(),
              seqs.back(), bad_decode);
  EXPECT_NEAR(rate, 30.0, 1.0);
  EXPECT_EQ(bad_decode, 0);
  EXPECT_EQ(seqs.back() - seqs.front() + 1, seqs.size()) << "no frame lost or skipped on loopback";
  for (std::size_t i = 1; i < seqs.size(); ++i) {
    EXPECT_GT(seqs[i], seqs[i - 1]);
    EXPECT_GT(stamps[i], stamps[i - 1]);
  }

  // The header carries the model the frames were rendered with.
  const geometry::CameraModel cam =
      geometry::CameraModel::from_fov(320, 240, 0.5 * geometry::kPi, {0.12, 0.0});
  EXPECT_EQ(hdr.encoding, cohelm_camera_ENCODING_JPEG);
  EXPECT_EQ(hdr.width, 320);
  EXPECT_EQ(hdr.height, 240);
  EXPECT_DOUBLE_EQ(hdr.fx_px, cam.fx_px);
  EXPECT_DOUBLE_EQ(hdr.fy_px, cam.fy_px);
  EXPECT_DOUBLE_EQ(hdr.cx_px, cam.cx_px);
  EXPECT_DOUBLE_EQ(hdr.cy_px, cam.cy_px);
  EXPECT_DOUBLE_EQ(hdr.offset_xi_m, 0.12);
  EXPECT_DOUBLE_EQ(hdr.offset_eta_m, 0.0);
  EXPECT_NE(hdr.intrinsics_id, 0u);

  // At the start the tape runs straight ahead from the vehicle: red up the image's centre
  // column above the optical centre, plain surface 0.4 m to the vehicle's right.
  ASSERT_FALSE(last.empty());
  const cv::Vec3b ahead = last.at<cv::Vec3b>(60, 160);
  const int u_right = static_cast<int>(std::lround(cam.cx_px - cam.fx_px * 0.4 / 0.7));
  const cv::Vec3b right = last.at<cv::Vec3b>(60, u_right);
  std::printf("BGR ahead (%d %d %d), right (%d %d %d)\n", ahead[0], ahead[1], ahead[2], right[0], right[1],
              right[2]);
  EXPECT_GT(ahead[2], 150);
  EXPECT_LT(ahead[0], 100);
  EXPECT_GT(right[0], 150) << "the pool surface is bright and bluish";
}

TEST(VehicleIoStreams, TruthKeeps100HzWhileTheCameraRendersLargeFrames) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  Collector<Truth> truth(pp, dds::topics::kSimTruth);
  dds::Reader<cohelm_camera_CameraImage> cam(pp, std::string(dds::topics::kCameraImage), dds::Profile::Sensor,
                                             {}, true, 64);
  // 1280x720 costs ~10 ms a frame (bench_render): inline in a 100 Hz loop it would overrun
  // every third cycle and the truth would fall to about 70 Hz.
  auto vio = start_vehicle_io({"--set", "camera.width_px=1280", "--set", "camera.height_px=720"});
  sleep_s(1.0);
  const int64_t w0 = dds::now_ns();
  std::vector<int64_t> frames;
  while (static_cast<double>(dds::now_ns() - w0) * 1e-9 < 4.0) {
    if (cam.wait(std::chrono::milliseconds(50)))
      cam.take_each([&](const cohelm_camera_CameraImage& im, const dds_sample_info_t&) {
        frames.push_back(im.stamp_ns);
      });
  }
  const int64_t w1 = dds::now_ns() - 100'000'000;  // leave the last 0.1 s for delivery
  std::vector<int64_t> st;
  for (const auto& r : truth.all())
    if (r.v.stamp_ns >= w0 && r.v.stamp_ns < w1) st.push_back(r.v.stamp_ns);
  ASSERT_GE(st.size(), 100u);
  const double span_s = static_cast<double>(w1 - w0) * 1e-9;
  std::vector<double> gaps_ms;
  double gap_max_ms = 0.0;
  for (std::size_t i = 1; i < st.size(); ++i) {
    gaps_ms.push_back(static_cast<double>(st[i] - st[i - 1]) * 1e-6);
    gap_max_ms = std::max(gap_max_ms, static_cast<double>(st[i] - st[i - 1]) * 1e-6);
  }
  std::sort(gaps_ms.begin(), gaps_ms.end());
  const double gap_median_ms = gaps_ms[gaps_ms.size() / 2];
  const double truth_hz = static_cast<double>(st.size()) / span_s;
  const double cam_hz = frames.size() > 1 ? static_cast<double>(frames.size() - 1) /
                                                (static_cast<double>(frames.back() - frames.front()) * 1e-9)
                                          : 0.0;
  std::printf(
      "1280x720 camera %.2f Hz; sim/truth %.2f Hz by stamps, median period %.2f ms, largest gap %.1f ms\n",
      cam_hz, truth_hz, gap_median_ms, gap_max_ms);
  // 99.8 Hz measured on a quiet machine; the floor leaves room for a 0.25 s stall of a busy one.
  EXPECT_GE(truth_hz, 93.0);
  EXPECT_LE(truth_hz, 101.0);
  EXPECT_NEAR(gap_median_ms, 10.0, 0.5);
  EXPECT_GE(cam_hz, 25.0);
}

TEST(VehicleIoStreams, RefusalsExitWithStatus2) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases{
      {{"--backend", "ardupilot"}, "unknown backend"},
      {{"--backend", "mavlink", "--set", "mavlink.link=tcp"}, "mavlink.link"},
      {{"--backend", "mavlink", "--set", "mavlink.host=vehicle.local"}, "mavlink.host"},
      {{"--backend", "mavlink", "--set", "mavlink.sysid=1"}, "mavlink.sysid"},
      {{"--set", "rates.truth_hz=500"}, "rates.truth_hz"},
      {{"--set", "sim.scenario=no_such_scenario"}, "sim.scenario"},
      {{"--set", "command.depth_min_m=0.1"}, "command.depth_min_m"},
      {{"--rate-factor", "100"}, "rate-factor"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv{bin("vehicle_io")};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    SCOPED_TRACE(argv.back());
    auto [rc, out] = cohelm::testing::run("vehicle_io", argv, std::chrono::seconds(20));
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find(c.needle), std::string::npos) << out;
    EXPECT_EQ(out.find("] ready"), std::string::npos) << "refused before getting ready";
  }
}

TEST(VehicleIoStreams, MavlinkPortInUseExitsWithStatus2NamingTheAddress) {
  // Another process (a second vehicle_io, QGroundControl) already holds the port.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(24799);
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
  auto [rc, out] = cohelm::testing::run("vehicle_io",
                                        {bin("vehicle_io"), "--backend", "mavlink", "--set",
                                         "mavlink.host=127.0.0.1", "--set", "mavlink.port=24799"},
                                        std::chrono::seconds(20));
  ::close(fd);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("cannot bind 127.0.0.1:24799"), std::string::npos) << out;
}
