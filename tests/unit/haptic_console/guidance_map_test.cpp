// The console's judgement of control/guidance by the stick map it carries, and the
// rate-limited log of the verdicts (core/guidance_map.hpp).
#include <gtest/gtest.h>

#include "services/haptic_console/core/guidance_map.hpp"

using namespace cohelm::haptic_console;
using cohelm::stickmap::StickShape;

namespace {

const StickShape kConsole{0.5, 0.35, 0.02, 0.2};

StickShape with_rounding(double r) {
  StickShape s = kConsole;
  s.rounding = r;
  return s;
}

}  // namespace

TEST(GuidanceMap, SameMapIsAcceptedDifferentIsRefusedWithTheKeyAbsentIsUnknown) {
  const MapVerdict same = judge_stick_map(kConsole, kConsole);
  EXPECT_EQ(same.match, MapMatch::kSame);
  EXPECT_TRUE(same.accept());
  EXPECT_TRUE(same.reason.empty());

  const MapVerdict differs = judge_stick_map(with_rounding(0.3), kConsole);
  EXPECT_EQ(differs.match, MapMatch::kDiffers);
  EXPECT_FALSE(differs.accept());
  EXPECT_EQ(differs.reason, "stick map differs from control's: stick_map.rounding control 0.3 console 0.2");

  const MapVerdict unknown = judge_stick_map(std::nullopt, kConsole);
  EXPECT_EQ(unknown.match, MapMatch::kUnknown);
  EXPECT_TRUE(unknown.accept());
  EXPECT_TRUE(unknown.reason.empty());
}

TEST(GuidanceMapLog, ASteadyVerdictIsLoggedOnce) {
  MapVerdictLog log(1.0);
  const MapVerdict differs = judge_stick_map(with_rounding(0.3), kConsole);
  auto line = log.note(differs, 10.0);
  ASSERT_TRUE(line);
  EXPECT_EQ(line->level, MapVerdictLog::Level::kError);
  EXPECT_EQ(
      line->text,
      "control/guidance refused: stick map differs from control's: stick_map.rounding control 0.3 console "
      "0.2; no haptic pull until both use the same stick_map.* values");
  // 50 Hz for a minute: nothing more.
  for (int i = 1; i < 3000; ++i) EXPECT_FALSE(log.note(differs, 10.0 + i * 0.02)) << i;

  MapVerdictLog unknown_log(1.0);
  line = unknown_log.note(judge_stick_map(std::nullopt, kConsole), 0.0);
  ASSERT_TRUE(line);
  EXPECT_EQ(line->level, MapVerdictLog::Level::kWarn);
  EXPECT_NE(line->text.find("carries no stick map"), std::string::npos) << line->text;
  EXPECT_FALSE(unknown_log.note(judge_stick_map(std::nullopt, kConsole), 5.0));

  MapVerdictLog same_log(1.0);
  line = same_log.note(judge_stick_map(kConsole, kConsole), 0.0);
  ASSERT_TRUE(line);
  EXPECT_EQ(line->level, MapVerdictLog::Level::kInfo);
  EXPECT_EQ(line->text, "control/guidance: control's stick map is the console's");
}

TEST(GuidanceMapLog, ChangesAreLoggedAtMostOncePerQuietTimeAndTheLastStateIsNotLost) {
  MapVerdictLog log(1.0);
  const MapVerdict same = judge_stick_map(kConsole, kConsole);
  const MapVerdict differs = judge_stick_map(with_rounding(0.3), kConsole);
  const MapVerdict differs_other = judge_stick_map(with_rounding(0.4), kConsole);
  ASSERT_TRUE(log.note(same, 0.0));
  // Two controls with different maps alternate at 100 Hz: one line per second at most.
  int lines = 0;
  for (int i = 0; i < 500; ++i) {
    if (log.note(i % 2 == 0 ? differs : same, 0.01 + i * 0.01)) ++lines;
  }
  EXPECT_GE(lines, 4);
  EXPECT_LE(lines, 5);
  // A change within the quiet time is held back, and logged once the quiet time is over.
  MapVerdictLog log2(1.0);
  ASSERT_TRUE(log2.note(differs, 0.0));
  EXPECT_FALSE(log2.note(differs_other, 0.5));
  const auto later = log2.note(differs_other, 1.2);
  ASSERT_TRUE(later);
  EXPECT_NE(later->text.find("control 0.4 console 0.2"), std::string::npos) << later->text;
  // Back to the same map: said so.
  const auto again = log2.note(same, 3.0);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->text, "control/guidance: control's stick map is the console's again: accepted");
}
