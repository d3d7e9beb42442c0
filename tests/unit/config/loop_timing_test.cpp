// common/runtime/loop_timing: the one deadline loop (RateLoop and the console's 1 kHz loop)
// and the one-second window maxima (control's cycle_max_ms).
#include <gtest/gtest.h>

#include "common/runtime/loop_timing.hpp"

namespace rt = cohelm::runtime;

TEST(WindowMax, KeepsTheLastFullWindowAndTheCurrentOne) {
  rt::WindowMax w(1000);
  w.add(0, 3.0);
  w.add(500, 5.0);
  EXPECT_EQ(w.last_full(), 0.0);
  EXPECT_EQ(w.recent(), 5.0);
  w.add(1200, 1.0);  // a new window: the previous one (max 5) is complete
  EXPECT_EQ(w.last_full(), 5.0);
  EXPECT_EQ(w.recent(), 5.0);
  w.add(2300, 2.0);
  EXPECT_EQ(w.last_full(), 1.0);
  EXPECT_EQ(w.recent(), 2.0);
}

// 200 Hz for 60 cycles with one overrun of 12 ms: the overrun is counted and the loop
// re-phases: the cycles after it are a period apart, not back to back (without the re-phase
// the two deadlines missed during the overrun would run at once, periods of microseconds).
// A loaded machine may wake a cycle late, and then the next one comes early, but not
// within 0.3 ms of it.
TEST(DeadlineLoop, KeepsDeadlinesCountsOverrunsAndRephases) {
  rt::LoopTiming timing(0.005);
  rt::DeadlineLoop loop(200.0, &timing);
  int short_periods = 0;
  for (int i = 0; i < 60; ++i) {
    loop.wait();
    if (i > 30 && i <= 33 && loop.last_period_s() < 0.0003) ++short_periods;
    if (i == 30) rt::sleep_until_ns(rt::mono_ns() + 12'000'000);
    loop.done();
  }
  EXPECT_EQ(loop.stats().cycles, 60u);
  EXPECT_EQ(loop.stats().overruns, 1u);
  EXPECT_GE(loop.stats().work_max_ms, 12.0);
  EXPECT_EQ(short_periods, 0) << "after the overrun the loop ran cycles back to back";
  const rt::LoopTiming::Summary s = timing.summary();
  EXPECT_EQ(s.cycles, 60u);
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_GE(s.long_periods, 1u);
  EXPECT_NEAR(s.period_p50_ms, 5.0, 1.5);
}
