// The pilot's arming requests as vehicle_io acts on them: once per new count, per writer,
// with the first sample of a writer only a baseline; DISARM never refused.
#include <gtest/gtest.h>

#include "services/vehicle_io/core/sim/arm_requests.hpp"

using namespace cohelm::vehicle_io::sim;

namespace {
constexpr int kNone = 0, kArm = 1, kDisarm = 2;
}

TEST(ArmRequests, ActsOncePerNewCountAndARepeatIsNew) {
  ArmRequests a;
  EXPECT_EQ(a.on_sample({7, kNone, 0, true}), ArmAction::kNone) << "baseline";
  EXPECT_EQ(a.on_sample({7, kNone, 0, true}), ArmAction::kNone);
  EXPECT_EQ(a.on_sample({7, kDisarm, 1, true}), ArmAction::kDisarm);
  EXPECT_EQ(a.on_sample({7, kDisarm, 1, true}), ArmAction::kNone) << "the same request, resent at 100 Hz";
  EXPECT_EQ(a.on_sample({7, kArm, 2, true}), ArmAction::kArm);
  EXPECT_EQ(a.on_sample({7, kArm, 3, true}), ArmAction::kArm) << "ARM, ARM: a new request";
  EXPECT_EQ(a.arms(), 2u);
  EXPECT_EQ(a.disarms(), 1u);
}

TEST(ArmRequests, AWritersFirstSampleIsOnlyTheBaseline) {
  ArmRequests a;
  // vehicle_io (re)started while a console's last request was ARM: not acted on.
  EXPECT_EQ(a.on_sample({1, kArm, 5, true}), ArmAction::kNone);
  // A second console's counts are its own.
  EXPECT_EQ(a.on_sample({2, kDisarm, 9, true}), ArmAction::kNone);
  EXPECT_EQ(a.on_sample({1, kArm, 5, true}), ArmAction::kNone);
  EXPECT_EQ(a.on_sample({2, kDisarm, 10, true}), ArmAction::kDisarm);
  EXPECT_EQ(a.on_sample({1, kDisarm, 6, true}), ArmAction::kDisarm);
  // More writers than slots: the least recently used is forgotten and starts from a baseline.
  for (std::uint64_t w = 10; w < 20; ++w) EXPECT_EQ(a.on_sample({w, kArm, 1, true}), ArmAction::kNone);
  EXPECT_EQ(a.on_sample({1, kArm, 7, true}), ArmAction::kNone) << "forgotten: a baseline again";
}

TEST(ArmRequests, ArmNeedsAnOkDeviceDisarmNothingAndUnknownValuesAreIgnored) {
  ArmRequests a;
  a.on_sample({3, kNone, 0, true});
  EXPECT_EQ(a.on_sample({3, kArm, 1, false}), ArmAction::kRefused);
  EXPECT_EQ(a.refused(), 1u);
  EXPECT_EQ(a.on_sample({3, kDisarm, 2, false}), ArmAction::kDisarm) << "disarming is never blocked";
  EXPECT_EQ(a.on_sample({3, 7, 3, true}), ArmAction::kNone) << "a value this build does not know";
  EXPECT_EQ(a.on_sample({3, kNone, 4, true}), ArmAction::kNone);
}
