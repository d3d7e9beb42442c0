// CSV rows of IDL types (common/dds/csv.hpp), and the rows of recordings made before
// fields were appended to an @appendable type.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "common/dds/csv.hpp"

using namespace cohelm::dds;

namespace {

using Event = cohelm_mission_TrialEvent;

// trial_event.csv's columns before the typed seeds (issue 16), recv_ns excluded.
const std::vector<std::string> kOldEventColumns{"stamp_ns", "kind",  "trial_index", "participant",
                                                "mode",     "value", "detail"};

}  // namespace

TEST(Csv, ARowReadsBackFieldForField) {
  Event e{};
  e.stamp_ns = 123;
  e.kind = cohelm_mission_EVENT_TRIAL_START;
  e.trial_index = 2;
  e.participant = 3;
  std::snprintf(e.mode, sizeof e.mode, "CC");
  std::snprintf(e.detail, sizeof e.detail, "a, \"quoted\" text");
  e.seeds_set = true;
  e.population_seed = 18446744073709551615ULL;
  e.trial_seed = 99;
  std::string line = "7";
  for (const auto& c : csv::row(e)) line += "," + c;
  std::vector<std::string> cells;
  ASSERT_TRUE(csv::split(line, cells));
  Event back{};
  csv::parse_row(cells, 1, back);
  EXPECT_EQ(back.stamp_ns, 123);
  EXPECT_EQ(back.kind, cohelm_mission_EVENT_TRIAL_START);
  EXPECT_STREQ(back.detail, "a, \"quoted\" text");
  EXPECT_TRUE(back.seeds_set);
  EXPECT_EQ(back.population_seed, 18446744073709551615ULL);
  EXPECT_EQ(back.trial_seed, 99u);
}

TEST(Csv, AnOldAppendableRecordingFitsAndItsMissingFieldsReadAsDefaults) {
  ASSERT_TRUE(csv::appendable<Event>());
  const std::vector<std::string> now = csv::header<Event>();
  EXPECT_EQ(csv::columns_recorded<Event>(now), now.size());
  ASSERT_EQ(now.size(), kOldEventColumns.size() + 3) << "the typed seeds are the last three columns";
  EXPECT_EQ(csv::columns_recorded<Event>(kOldEventColumns), kOldEventColumns.size());

  // A row as the recorder wrote it before: recv_ns, then the seven old columns.
  std::vector<std::string> cells;
  ASSERT_TRUE(csv::split("1000,5,EVENT_TRIAL_START,1,4,CC,1,population_seed=7 trial_seed=99", cells));
  csv::pad_row<Event>(cells, 1, kOldEventColumns.size());
  ASSERT_EQ(cells.size(), now.size() + 1);
  Event e{};
  e.seeds_set = true;  // overwritten by the defaults
  e.trial_seed = 5;
  csv::parse_row(cells, 1, e);
  EXPECT_EQ(e.participant, 4);
  EXPECT_STREQ(e.detail, "population_seed=7 trial_seed=99");
  EXPECT_FALSE(e.seeds_set);
  EXPECT_EQ(e.population_seed, 0u);
  EXPECT_EQ(e.trial_seed, 0u);
}

TEST(Csv, OtherColumnsDoNotFit) {
  std::vector<std::string> reordered = kOldEventColumns;
  std::swap(reordered[0], reordered[1]);
  EXPECT_EQ(csv::columns_recorded<Event>(reordered), 0u);
  std::vector<std::string> longer = csv::header<Event>();
  longer.push_back("from_the_future");
  EXPECT_EQ(csv::columns_recorded<Event>(longer), 0u);
  EXPECT_EQ(csv::columns_recorded<Event>({}), 0u);
  // A @final type has exactly its columns: no prefix.
  using Image = cohelm_camera_CameraImage;
  ASSERT_FALSE(csv::appendable<Image>());
  std::vector<std::string> image = csv::header<Image>();
  EXPECT_EQ(csv::columns_recorded<Image>(image), image.size());
  image.pop_back();
  EXPECT_EQ(csv::columns_recorded<Image>(image), 0u);
}
