// The seeds of a TRIAL_START (core/trial_setup.hpp): the typed fields, and the detail text
// of events from before them.
#include <gtest/gtest.h>

#include "services/haptic_console/core/trial_setup.hpp"

using namespace cohelm::haptic_console;

TEST(TrialSeeds, TheTypedFieldsWinOverTheDetailText) {
  const auto s = trial_seeds(true, 7, 99, "population_seed=1 trial_seed=2");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->population_seed, 7u);
  EXPECT_EQ(s->trial_seed, 99u);
  // Zero is a seed like any other: seeds_set says the fields are there, not their value.
  const auto z = trial_seeds(true, 0, 0, "");
  ASSERT_TRUE(z);
  EXPECT_EQ(z->population_seed, 0u);
  EXPECT_EQ(z->trial_seed, 0u);
  const auto big = trial_seeds(true, 18446744073709551615ULL, 1, "goal reached");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->population_seed, 18446744073709551615ULL);
}

TEST(TrialSeeds, AnOldFormatEventFallsBackToTheDetailText) {
  // An event from before the typed fields reads them as 0 / false.
  const auto s = trial_seeds(false, 0, 0, "population_seed=7 trial_seed=99");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->population_seed, 7u);
  EXPECT_EQ(s->trial_seed, 99u);
  EXPECT_FALSE(trial_seeds(false, 0, 0, "seeds unknown"));
  EXPECT_FALSE(trial_seeds(false, 5, 6, "")) << "values without seeds_set are not trusted";
}
