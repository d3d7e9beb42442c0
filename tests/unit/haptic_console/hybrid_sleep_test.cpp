// The hybrid sleep's deadline arithmetic (core/hybrid_sleep.hpp): where it sleeps to, when
// it spins and that the spin is bounded whatever the clock says.
#include <gtest/gtest.h>

#include <cstdint>

#include "services/haptic_console/core/hybrid_sleep.hpp"

namespace cohelm::haptic_console {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kUs = 1'000;

TEST(HybridSleep, SleepsToTheSpinWindowBeforeTheDeadline) {
  const SleepPlan p = plan_sleep(10 * kMs, 11 * kMs, 150 * kUs);
  EXPECT_TRUE(p.sleep);
  EXPECT_EQ(p.sleep_until_ns, 11 * kMs - 150 * kUs);
}

TEST(HybridSleep, NoSpinIsAPlainSleepToTheDeadline) {
  const SleepPlan p = plan_sleep(10 * kMs, 11 * kMs, 0);
  EXPECT_TRUE(p.sleep);
  EXPECT_EQ(p.sleep_until_ns, 11 * kMs);
  EXPECT_FALSE(spin_on(10 * kMs + 999 * kUs, 11 * kMs, 10 * kMs + 999 * kUs, 0)) << "no spin at all";
  const SleepPlan neg = plan_sleep(10 * kMs, 11 * kMs, -5);
  EXPECT_EQ(neg.sleep_until_ns, 11 * kMs) << "a negative spin counts as none";
}

TEST(HybridSleep, InsideTheWindowOrLateItDoesNotSleep) {
  EXPECT_FALSE(plan_sleep(11 * kMs - 100 * kUs, 11 * kMs, 150 * kUs).sleep) << "inside the window";
  EXPECT_FALSE(plan_sleep(11 * kMs - 150 * kUs, 11 * kMs, 150 * kUs).sleep) << "at its start";
  EXPECT_FALSE(plan_sleep(12 * kMs, 11 * kMs, 150 * kUs).sleep) << "past the deadline";
  EXPECT_FALSE(spin_on(12 * kMs, 11 * kMs, 12 * kMs, 150 * kUs)) << "late: no spin";
}

TEST(HybridSleep, TheSpinEndsAtTheDeadline) {
  const std::int64_t start = 11 * kMs - 150 * kUs;
  EXPECT_TRUE(spin_on(start, 11 * kMs, start, 150 * kUs));
  EXPECT_TRUE(spin_on(11 * kMs - 1, 11 * kMs, start, 150 * kUs));
  EXPECT_FALSE(spin_on(11 * kMs, 11 * kMs, start, 150 * kUs));
}

TEST(HybridSleep, TheSpinIsBoundedByItsLengthAndTheMaximum) {
  // A sleep that returned early (a deadline far off) spins at most spin_ns, not to the deadline.
  const std::int64_t start = 5 * kMs;
  EXPECT_TRUE(spin_on(start + 149 * kUs, 11 * kMs, start, 150 * kUs));
  EXPECT_FALSE(spin_on(start + 150 * kUs, 11 * kMs, start, 150 * kUs));
  // A spin asked beyond kSpinMaxNs is clamped to it, in both functions.
  EXPECT_EQ(plan_sleep(0, 10 * kMs, 50 * kMs).sleep_until_ns, 10 * kMs - kSpinMaxNs);
  EXPECT_FALSE(spin_on(kSpinMaxNs, 10 * kMs, 0, 50 * kMs));
  EXPECT_TRUE(spin_on(kSpinMaxNs - 1, 10 * kMs, 0, 50 * kMs));
}

}  // namespace
}  // namespace cohelm::haptic_console
