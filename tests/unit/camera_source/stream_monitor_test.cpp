#include "services/camera_source/core/stream_monitor.hpp"

#include <gtest/gtest.h>

using namespace cohelm::camera_source;

namespace {
RtpInfo pkt(bool sps = false, bool pps = false, bool idr = false) {
  RtpInfo r;
  r.valid = true;
  r.has_sps = sps;
  r.has_pps = pps;
  r.has_idr = idr;
  return r;
}
RtpInfo garbage() {
  RtpInfo r;
  r.why = "not RTP version 2";
  return r;
}
std::vector<StreamState> states(StreamMonitor& m) {
  std::vector<StreamState> s;
  for (const auto& t : m.take_transitions()) s.push_back(t.state);
  return s;
}
using S = StreamState;
}  // namespace

TEST(StreamMonitor, StartsTheDecoderAtOnceAndReportsNoStream) {
  StreamMonitor m;
  EXPECT_EQ(m.state(), S::kNoStream);
  EXPECT_TRUE(m.tick(0.0));
  m.on_decoder_started(0.0);
  EXPECT_FALSE(m.tick(0.5));
  EXPECT_FALSE(m.tick(100.0));  // no stream is not a reason to restart
  EXPECT_EQ(m.state(), S::kNoStream);
  EXPECT_TRUE(states(m).empty());
}

TEST(StreamMonitor, LateStreamWaitsForTheKeyframeThenStreams) {
  StreamMonitor m;
  m.tick(0.0);
  m.on_decoder_started(0.0);
  // Packets of a stream joined in the middle: no SPS/PPS for up to 10 s (BlueOS).
  for (double t = 5.0; t < 14.0; t += 0.033) {
    EXPECT_TRUE(m.on_datagram(t, pkt()));
    m.tick(t);
  }
  EXPECT_EQ(states(m), (std::vector<S>{S::kWaitingKeyframe}));
  m.on_datagram(14.0, pkt(true, true, false));
  m.on_datagram(14.001, pkt(false, false, true));
  m.on_frame(14.01, 640, 480);
  EXPECT_EQ(m.state(), S::kStreaming);
  EXPECT_EQ(m.take_transitions().back().text, "streaming 640x480");
  EXPECT_FALSE(m.tick(14.02));
  EXPECT_EQ(m.decoder_restarts(), 0u);
}

TEST(StreamMonitor, StopsAndResumes) {
  StreamMonitor m({2.0, 1.0, 3.0, 1.0});
  m.tick(0);
  m.on_decoder_started(0);
  double t = 0.1;
  for (; t < 3.0; t += 0.033) {
    m.on_datagram(t, pkt(true, true, true));
    m.on_frame(t + 0.005, 640, 480);
    m.tick(t);
  }
  EXPECT_EQ(states(m), (std::vector<S>{S::kWaitingKeyframe, S::kStreaming}));
  m.tick(t + 1.5);
  EXPECT_EQ(m.state(), S::kWaitingKeyframe);  // packets stopped 1.5 s ago: no frame for 1 s yet...
  m.tick(t + 2.5);
  EXPECT_EQ(m.state(), S::kStopped);  // ...and no packet for 2 s: stopped
  EXPECT_EQ(states(m), (std::vector<S>{S::kWaitingKeyframe, S::kStopped}));
  EXPECT_FALSE(m.tick(t + 60));  // the decoder keeps listening, no restart
  m.on_datagram(t + 61, pkt(true, true, true));
  m.on_frame(t + 61.01, 640, 480);
  EXPECT_EQ(states(m), (std::vector<S>{S::kWaitingKeyframe, S::kStreaming}));
}

TEST(StreamMonitor, ResolutionChangeIsReportedAndAnUnfittingSizeHeld) {
  StreamMonitor m;
  m.tick(0);
  m.on_decoder_started(0);
  m.on_datagram(0.1, pkt(true, true, true));
  m.on_frame(0.1, 640, 480);
  m.take_transitions();
  m.on_frame(0.2, 320, 240);
  EXPECT_EQ(states(m), (std::vector<S>{S::kResolutionChange, S::kStreaming}));
  EXPECT_EQ(m.resolution_changes(), 1u);
  m.on_frame(0.3, 320, 180, "aspect ratio differs from the calibration");
  m.on_frame(0.33, 320, 180, "aspect ratio differs from the calibration");
  m.on_datagram(0.34, pkt());
  m.tick(0.34);
  EXPECT_EQ(states(m), (std::vector<S>{S::kResolutionChange, S::kResolutionChange}));
  EXPECT_EQ(m.state(), S::kResolutionChange);
  EXPECT_EQ(m.refused(), 2u);
  EXPECT_EQ(m.published(), 2u);
}

TEST(StreamMonitor, GarbageIsCountedAndNeverForwarded) {
  StreamMonitor m;
  m.tick(0);
  m.on_decoder_started(0);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(m.on_datagram(0.001 * i, garbage()));
  EXPECT_EQ(m.bad_packets(), 1000u);
  EXPECT_EQ(m.packets(), 0u);
  EXPECT_STREQ(m.last_bad_reason(), "not RTP version 2");
  EXPECT_EQ(m.state(), S::kNoStream);
}

TEST(StreamMonitor, ReplacesADecoderThatDecodesNothingFromAKeyframe) {
  StreamMonitor m({2.0, 1.0, 3.0, 1.0});
  m.tick(0);
  m.on_decoder_started(0);
  double t = 0.0;
  for (; t < 3.0; t += 0.05) {
    m.on_datagram(t, pkt(true, true, true));
    EXPECT_FALSE(m.tick(t));
  }
  bool restart = false;
  for (; t < 5.0 && !restart; t += 0.05) {
    m.on_datagram(t, pkt());
    restart = m.tick(t);
  }
  ASSERT_TRUE(restart);
  EXPECT_EQ(m.state(), S::kReconnecting);
  EXPECT_FALSE(m.decoder_running());
  m.on_decoder_started(t);
  EXPECT_EQ(m.decoder_restarts(), 1u);
  EXPECT_EQ(m.state(), S::kWaitingKeyframe);
}

TEST(StreamMonitor, RestartsAnExitedDecoderAfterTheBackoff) {
  StreamMonitor m({2.0, 1.0, 3.0, 1.0});
  m.tick(0);
  m.on_decoder_started(0);
  m.on_decoder_exited(0.2, "exit status 1");
  EXPECT_EQ(m.state(), S::kReconnecting);
  EXPECT_FALSE(m.on_datagram(0.3, pkt()));  // nobody to forward to
  EXPECT_FALSE(m.tick(0.5));
  EXPECT_TRUE(m.tick(1.01));
  m.on_decoder_started(1.01);
  EXPECT_EQ(m.state(), S::kWaitingKeyframe);  // a packet came 0.7 s ago
  EXPECT_TRUE(m.on_datagram(1.1, pkt()));
}
