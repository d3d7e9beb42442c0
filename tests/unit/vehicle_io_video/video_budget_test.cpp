// The video budget against a model of a shaped tether: a link of capacity C kbit/s that
// delivers every frame while the stream fits and, past it, loses frames faster than the
// excess (one lost IP fragment loses the whole frame, as tbf does to the JPEG stream).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "services/vehicle_io/core/video/video_budget.hpp"

namespace video = cohelm::vehicle_io::video;

namespace {

// Bytes of one 640x480 pool frame at a JPEG quality (about the renderer's sizes: 18 KB at 85),
// and a quarter of it at half size (measured over the tether: 3.3-3.8 KB at quality 55).
std::size_t frame_bytes(int quality, int reduce = 1) {
  return static_cast<std::size_t>((4000 + 165 * quality) / (reduce * reduce));
}
std::size_t frame_bytes(const video::Level& l) { return frame_bytes(l.quality, l.reduce); }

struct Link {
  double capacity_kbit_s;
  // Fraction of frames delivered when `offered` kbit/s are sent.
  double delivered(double offered) const {
    if (offered <= capacity_kbit_s) return 1.0;
    return std::max(0.0, 1.0 - 3.0 * (offered - capacity_kbit_s) / offered);
  }
};

struct Sender {
  video::VideoBudget budget;
  double t_s{0.0};
  uint32_t seq{0};
  explicit Sender(video::BudgetParams p = with_prior()) : budget(std::move(p)) {}
  static video::BudgetParams with_prior() {
    video::BudgetParams p;
    p.initial_frame_bytes = static_cast<double>(frame_bytes(85));
    p.start_kbit_s = 1500.0;  // a slow start, as on a narrow tether
    return p;
  }

  // Sends for `seconds` over the link with a report every 0.5 s; returns the offered rate
  // of the last window, kbit/s.
  double drive(const Link& link, double seconds, bool report = true) {
    double offered = 0.0;
    const double end = t_s + seconds;
    while (t_s < end - 1e-9) {
      const auto& l = budget.current();
      const int n = std::max(1, static_cast<int>(std::lround(l.fps * 0.5)));
      const std::size_t bytes = frame_bytes(l);
      offered = l.fps * static_cast<double>(bytes) * 8.0 / 1000.0;
      const double frac = link.delivered(offered);
      video::Feedback fb;
      fb.window_s = 0.5;
      uint32_t got = 0;
      double credit = 0.0;
      for (int i = 0; i < n; ++i) {
        ++seq;
        budget.on_sent(t_s + 0.5 * i / n, seq, bytes, budget.level());
        credit += frac;  // deterministic: every k-th frame arrives
        if (credit >= 1.0 - 1e-9) {
          credit -= 1.0;
          if (got == 0) fb.first_seq = seq;
          fb.last_seq = seq;
          ++got;
        }
      }
      fb.frames_received = got;
      fb.bytes_received = static_cast<uint64_t>(got) * bytes;
      t_s += 0.5;
      if (report)
        budget.on_feedback(t_s, fb);
      else
        budget.tick(t_s);
    }
    return offered;
  }
};

}  // namespace

TEST(VideoBudget, AnUnlimitedLinkGetsFullRateAndQualityAfterASlowStart) {
  Sender r;
  EXPECT_GT(r.budget.level(), 0u) << "starts below the full stream";
  r.drive({1e6}, 20.0);
  EXPECT_EQ(r.budget.level(), 0u);
  EXPECT_DOUBLE_EQ(r.budget.current().fps, 30.0);
  EXPECT_EQ(r.budget.current().quality, 85);
  EXPECT_DOUBLE_EQ(r.budget.delivered_frac(), 1.0);
}

// After settling for `settle_s`, 40 s over the link: the stream keeps at least `min_fps`, and
// at least 85 % of its frames arrive. It fits the link but for a probe for more every 20 s (the
// probe interval), and it tolerates up to 20 % loss before backing off (loss_threshold_frac
// 0.8: a real link loses a few % at random).
void expect_steady(Sender& r, const Link& link, double settle_s, double min_fps) {
  r.drive(link, settle_s);
  double delivered = 0.0;
  for (int w = 0; w < 80; ++w) {
    delivered += link.delivered(r.drive(link, 0.5)) / 80.0;
    EXPECT_GE(r.budget.current().fps, min_fps) << "window " << w;
  }
  EXPECT_GE(delivered, 0.85);
}

TEST(VideoBudget, ThreeMbitSettlesOnAStreamThatFitsAtTenHertzOrMore) {
  Sender r;
  expect_steady(r, {3000.0}, 10.0, 10.0);
  // And it uses the link: not the floor of the ladder.
  EXPECT_GT(r.budget.current().fps * static_cast<double>(frame_bytes(r.budget.current())) * 8.0 / 1000.0,
            1500.0);
}

TEST(VideoBudget, OneMbitSettlesAtFiveHertzOrMore) {
  Sender r;
  expect_steady(r, {1000.0}, 15.0, 5.0);
}

TEST(VideoBudget, ALinkTooNarrowForFullFramesAtTenHertzHalvesThemAndKeepsTheRate) {
  // 500 kbit/s: 10 Hz at quality 30 needs about 720 kbit/s in full size, 390 at half size and 15 Hz
  Sender r;
  expect_steady(r, {500.0}, 20.0, 10.0);
  EXPECT_EQ(r.budget.current().reduce, 2);
}

TEST(VideoBudget, ALinkThatComesBackGetsTheFullStreamBack) {
  Sender r;
  r.drive({2000.0}, 10.0);
  ASSERT_GT(r.budget.level(), 0u);
  // No growth past the failed rate for the 20 s probe interval, then 300 kbit/s per second
  // up to the 4.8 Mbit/s level 0 needs with its headroom, one level at a time.
  r.drive({1e6}, 15.0);
  EXPECT_GT(r.budget.level(), 0u) << "the probe interval holds the stream below the failed rate";
  r.drive({1e6}, 35.0);
  EXPECT_EQ(r.budget.level(), 0u);
}

TEST(VideoBudget, NothingArrivingBacksOffToTheFloorQuickly) {
  video::BudgetParams p = Sender::with_prior();
  Sender r(p);
  r.drive({1e6}, 2.0);
  r.drive({0.0}, 6.0);  // every frame lost: reports of 0 frames
  EXPECT_EQ(r.budget.current().reduce, 2) << "down to the half-size levels within 6 s";
  r.drive({0.0}, 4.0);
  EXPECT_DOUBLE_EQ(r.budget.budget_kbit_s(), p.min_kbit_s);
  // the best level that fits the floor (the cheapest ones are below it)
  const std::size_t lvl = r.budget.level();
  EXPECT_LE(r.budget.estimate_kbit_s(lvl), p.min_kbit_s);
  if (lvl > 0) {
    EXPECT_GT(r.budget.estimate_kbit_s(lvl - 1), p.min_kbit_s);
  }
}

TEST(VideoBudget, ACutLinkIsNoCongestion) {
  Sender r;
  const Link link{3000.0};
  r.drive(link, 30.0);
  const double before = r.budget.budget_kbit_s();
  // 3 s cut: frames are sent, no report arrives; then the first report after it covers every
  // frame sent into the dead link.
  for (int i = 0; i < 45; ++i) r.budget.on_sent(r.t_s + i / 15.0, ++r.seq, 14000, r.budget.level());
  r.t_s += 3.0;
  r.budget.on_feedback(r.t_s, {r.seq - 2, r.seq, 3, 3 * 14000, 0.5});
  EXPECT_DOUBLE_EQ(r.budget.budget_kbit_s(), before) << "no back-off for the frames lost in the cut";
  r.drive(link, 5.0);
  EXPECT_GE(r.budget.current().fps, 10.0);
}

// After a cut the link first carries what queued up while it was down (reliable samples,
// discovery): the frames of that half second are lost to it, not to the stream's rate.
TEST(VideoBudget, TheLinksResyncAfterACutIsNoCongestion) {
  auto after_cut = [](double resync_s, double report_after_s) {
    video::BudgetParams p = Sender::with_prior();
    p.resync_s = resync_s;
    Sender r(p);
    r.drive({3000.0}, 30.0);
    const double before = r.budget.budget_kbit_s();
    r.t_s += 3.0;  // the cut: no report
    // the first report after it (a baseline), then one with 5 of 20 frames delivered
    r.budget.on_feedback(r.t_s, {r.seq, r.seq, 1, 14000, 0.5});
    for (uint32_t i = 1; i <= 20; ++i) r.budget.on_sent(r.t_s + 0.02 * i, r.seq + i, 14000, r.budget.level());
    r.seq += 20;
    r.t_s += report_after_s;
    r.budget.on_feedback(r.t_s, {r.seq - 4, r.seq, 5, 5 * 14000, 0.5});
    return std::pair{before, r.budget.budget_kbit_s()};
  };
  const auto [before, within] = after_cut(1.0, 0.5);
  EXPECT_DOUBLE_EQ(within, before) << "a report within resync_s of the first after the cut is no verdict";
  const auto [before2, after] = after_cut(1.0, 1.1);
  EXPECT_LT(after, 0.6 * before2) << "after resync_s the same loss backs off (severe: squared)";
  const auto [before3, none] = after_cut(0.0, 0.5);
  EXPECT_LT(none, 0.6 * before3) << "resync_s 0: judged at once";
}

TEST(VideoBudget, WithoutReportsTheBudgetHolds) {
  Sender r;
  r.drive({100.0}, 10.0, /*report=*/false);
  EXPECT_DOUBLE_EQ(r.budget.budget_kbit_s(), 1500.0);
  // The level follows the measured frame sizes within that budget.
  EXPECT_LE(r.budget.estimate_kbit_s(r.budget.level()), r.budget.budget_kbit_s());
  EXPECT_GT(r.budget.estimate_kbit_s(r.budget.level() - 1), 0.9 * r.budget.budget_kbit_s());
}

TEST(VideoBudget, OneBackOffPerBurstOfLoss) {
  video::BudgetParams p = Sender::with_prior();
  p.start_kbit_s = p.max_kbit_s;  // the full stream from the start
  Sender r(p);
  r.drive({1e6}, 0.5);  // the first report: a baseline, no verdict
  const double before = r.budget.budget_kbit_s();
  // 14 of 20 frames: lossy (below 0.8), not severe (at least half arrived): one step of 0.7.
  auto lossy_report = [&](double t_s) {
    for (uint32_t i = 0; i < 20; ++i) r.budget.on_sent(t_s - 0.5 + 0.02 * i, r.seq + 1 + i, 18000, 0);
    r.seq += 20;
    r.budget.on_feedback(t_s, {r.seq - 19, r.seq, 14, 14 * frame_bytes(85), 0.5});
  };
  lossy_report(r.t_s + 0.5);
  const double after_one = r.budget.budget_kbit_s();
  EXPECT_LT(after_one, before);
  // From the stream's own rate (30 Hz of 18 KB = 4.3 Mbit/s), not from the 20 Mbit/s ceiling.
  EXPECT_NEAR(after_one, 0.7 * r.budget.estimate_kbit_s(0), 1e-6);
  lossy_report(r.t_s + 0.9);  // within the hold time: no second cut
  EXPECT_DOUBLE_EQ(r.budget.budget_kbit_s(), after_one);
  lossy_report(r.t_s + 1.7);  // after it: the next
  EXPECT_LT(r.budget.budget_kbit_s(), after_one);
}

TEST(VideoBudget, TheLadderStepsRateDownBeforeQuality) {
  const auto l = video::default_ladder(30.0);
  ASSERT_GE(l.size(), 8u);
  EXPECT_DOUBLE_EQ(l.front().fps, 30.0);
  EXPECT_EQ(l.front().quality, 85);
  EXPECT_EQ(l.front().reduce, 1);
  EXPECT_EQ(l.back().reduce, 2);
  EXPECT_DOUBLE_EQ(l.back().fps, 5.0);
  for (std::size_t i = 1; i < l.size(); ++i) {
    // every step is cheaper (by the size model above)
    EXPECT_LT(l[i].fps * static_cast<double>(frame_bytes(l[i])),
              l[i - 1].fps * static_cast<double>(frame_bytes(l[i - 1])))
        << "level " << i;
    EXPECT_GE(l[i].reduce, l[i - 1].reduce) << "the image is halved once, at the end";
    if (l[i].reduce > 1) {
      EXPECT_TRUE(l[i - 1].reduce > 1 || (l[i - 1].fps <= 10.0 && l[i - 1].quality <= 30))
          << "the full image goes only after 10 Hz at quality 30";
      continue;
    }
    EXPECT_LE(l[i].fps, l[i - 1].fps);
    EXPECT_LE(l[i].quality, l[i - 1].quality);
    EXPECT_TRUE(l[i].fps < l[i - 1].fps || l[i].quality < l[i - 1].quality) << "level " << i;
    if (l[i].quality < 85) {
      EXPECT_LE(l[i].fps, 15.0) << "quality drops only at 15 Hz or less";
    }
    if (l[i].fps < 15.0) {
      EXPECT_LE(l[i].quality, 55) << "the rate drops below 15 Hz only after quality came down";
    }
  }
}

TEST(VideoBudget, NotAdaptiveStaysOnTheFirstLevel) {
  video::BudgetParams p = Sender::with_prior();
  p.adaptive = false;
  Sender r(p);
  r.drive({500.0}, 10.0);
  EXPECT_EQ(r.budget.level(), 0u);
}

TEST(VideoBudget, BadParametersNameTheField) {
  auto rejects = [](video::BudgetParams p, const std::string& field) {
    try {
      video::validate(p);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0u) << e.what();
      return;
    }
    ADD_FAILURE() << field << " accepted";
  };
  video::BudgetParams p;
  p.min_kbit_s = 2 * p.max_kbit_s;
  rejects(p, "min_kbit_s");
  p = {};
  p.loss_threshold_frac = 0.99;
  p.recover_threshold_frac = 0.9;
  rejects(p, "loss_threshold_frac");
  p = {};
  p.start_kbit_s = 2 * p.max_kbit_s;
  rejects(p, "start_kbit_s");
  p = {};
  p.decrease_factor = 1.0;
  rejects(p, "decrease_factor");
  p = {};
  p.resync_s = -1.0;
  rejects(p, "resync_s");
  p = {};
  p.ladder = {{0.0, 50}};
  rejects(p, "ladder");
  EXPECT_NO_THROW(video::validate(video::BudgetParams{}));
}
