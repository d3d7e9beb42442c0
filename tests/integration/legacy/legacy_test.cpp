// Today's services against publishers of the types of before issue 16 (it_legacy_pub,
// before_issue16.idl: control/guidance without the stick map, trial/event without the typed
// seeds) over real DDS, and recordings made of them:
// - the console takes an older control's guidance unchecked (the stick is pulled) and says
//   so once;
// - the console takes an older TRIAL_START's seeds from its detail text, a new one's from
//   the typed fields (even when the text says otherwise);
// - the recorder records an older TRIAL_START; its replay, from recording.mcap (the old
//   bytes) and from trial_event.csv files with the old columns (with and without issue 13's
//   trailing src_ns), gives today's readers the event
//   with seeds_set false and the detail intact, which the console reads as above.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/dds/csv.hpp"
#include "tests/integration/haptic_console/console_bus.hpp"

using namespace cohelm;
using namespace cohelm::testing;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<Process> legacy(const std::vector<std::string>& args) {
  std::vector<std::string> argv{bin("it_legacy_pub")};
  argv.insert(argv.end(), args.begin(), args.end());
  auto p = std::make_unique<Process>("legacy", argv);
  if (!p->wait_for("\\[it_legacy_pub\\] ready", std::chrono::seconds(15)))
    throw std::runtime_error("it_legacy_pub did not start:\n" + p->output());
  return p;
}

std::vector<std::string> read_lines(const fs::path& f) {
  std::ifstream in(f);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

// The TRIAL_STARTs the bus has seen.
std::vector<EventMsg> starts(ConsoleBus& bus) {
  std::vector<EventMsg> out;
  for (const auto& e : bus.events())
    if (e.msg.kind == cohelm_mission_EVENT_TRIAL_START) out.push_back(e.msg);
  return out;
}

bool wait_starts(ConsoleBus& bus, std::size_t n, double timeout_s) {
  const double end = now_s() + timeout_s;
  while (now_s() < end) {
    if (starts(bus).size() >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

const char* kSeedsLine = "trial 1 \\(CC\\) started: participant 3, population seed 7, trial seed 99";

}  // namespace

TEST(LegacyPublishers, AnOlderControlsGuidanceIsAcceptedUncheckedAndSaidOnce) {
  auto console = start_console({"--hand", "none"});
  ASSERT_TRUE(console);
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  auto pub = legacy({"guidance", "0.15"});
  ASSERT_TRUE(
      console->wait_for("control/guidance carries no stick map \\(a control from before the check\\): "
                        "accepted unchecked",
                        std::chrono::seconds(10)))
      << console->output();
  const auto pulled =
      bus.wait_input([](const InputMsg& m) { return std::abs(m.phi_y_rad - 0.15) < 0.005; }, 10.0);
  ASSERT_TRUE(pulled) << "the stick did not follow the older control's guidance: "
                      << (bus.last_input() ? bus.last_input()->msg.phi_y_rad : -1.0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_EQ(console->count("carries no stick map"), 1) << "warned once";
  EXPECT_EQ(console->count("refused"), 0);
  EXPECT_EQ(pub->stop(), 0);
  EXPECT_EQ(console->stop(), 0);
}

TEST(LegacyPublishers, TheSeedsOfAnOlderTrialStartComeFromItsDetailANewOnesFromTheTypedFields) {
  auto console = start_console({"--hand", "none"});
  ASSERT_TRUE(console);
  {
    auto pub = legacy({"trial-start", "3", "CC", "population_seed=7 trial_seed=99"});
    EXPECT_TRUE(console->wait_for(kSeedsLine, std::chrono::seconds(10))) << console->output();
    EXPECT_EQ(pub->stop(), 0);
  }
  // Today's event: the typed fields, not the text.
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Writer<EventMsg> w(pp, "trial/event", dds::Profile::Latched, dds::QosConfig{});
  EventMsg e{};
  e.stamp_ns = dds::now_ns();
  e.kind = cohelm_mission_EVENT_TRIAL_START;
  e.trial_index = 2;
  e.participant = 4;
  std::snprintf(e.mode, sizeof e.mode, "MC");
  std::snprintf(e.detail, sizeof e.detail, "population_seed=1 trial_seed=2");
  e.seeds_set = true;
  e.population_seed = 8;
  e.trial_seed = 18446744073709551615ULL;
  ASSERT_TRUE(w.write(e));
  EXPECT_TRUE(console->wait_for(
      "trial 2 \\(MC\\) started: participant 4, population seed 8, trial seed 18446744073709551615",
      std::chrono::seconds(10)))
      << console->output();
  EXPECT_EQ(console->stop(), 0);
}

TEST(LegacyPublishers, ARecordingOfAnOlderTrialStartReplaysFromMcapAndFromOldCsvColumns) {
  const fs::path dir = fs::temp_directory_path() / ("cohelm_it_legacy_" + std::to_string(getpid()));
  fs::remove_all(dir);
  {
    Process rec("recorder", {bin("recorder"), "--out", dir.string()});
    ASSERT_TRUE(rec.wait_ready());
    auto pub = legacy({"trial-start", "3", "CC", "population_seed=7 trial_seed=99"});
    // Latched: the recorder gets it once matched; wait for its row on disk (flushed every 0.5 s).
    const double end = now_s() + 15.0;
    while (now_s() < end && read_lines(dir / "trial_event.csv").size() < 2)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(pub->stop(), 0);
    EXPECT_EQ(rec.stop(), 0);
  }
  const std::vector<std::string> csv_lines = read_lines(dir / "trial_event.csv");
  ASSERT_EQ(csv_lines.size(), 2u) << "header and the one event";

  // Recorders before issue 16 wrote the columns of the old type: the three appended ones
  // dropped (they sit before src_ns, the last column since issue 13); older ones still had
  // no src_ns either.
  const std::size_t fields = dds::csv::header<EventMsg>().size();
  const fs::path old_dir = dir.string() + "_oldcsv";
  const fs::path older_dir = dir.string() + "_oldercsv";
  for (const fs::path& d : {old_dir, older_dir}) {
    fs::remove_all(d);
    fs::create_directories(d);
    std::ofstream f(d / "trial_event.csv");
    for (const std::string& l : csv_lines) {
      std::vector<std::string> cells;
      ASSERT_TRUE(dds::csv::split(l, cells));
      ASSERT_EQ(cells.size(), fields + 2) << "recv_ns, the fields, src_ns: " << l;
      if (cells[0] == "recv_ns") {
        ASSERT_EQ(cells.back(), "src_ns");
      }
      cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(fields + 1 - 3),
                  cells.begin() + static_cast<std::ptrdiff_t>(fields + 1));
      if (d == older_dir) cells.pop_back();
      std::string out;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (i > 0) out += ',';
        out += dds::csv::quote(cells[i]);
      }
      if (cells[0] == "recv_ns") {
        EXPECT_EQ(out, std::string("recv_ns,stamp_ns,kind,trial_index,participant,mode,value,detail") +
                           (d == old_dir ? ",src_ns" : ""));
      }
      f << out << "\n";
    }
  }

  dds::Participant pp(dds::resolve_domain(std::nullopt));
  const std::vector<std::pair<fs::path, std::string>> sources{
      {dir, "mcap"}, {old_dir, "csv"}, {older_dir, "csv"}};
  for (const auto& [from, source] : sources) {
    SCOPED_TRACE(from.string() + " " + source);
    auto console = start_console({"--hand", "none"});
    ASSERT_TRUE(console);
    ConsoleBus bus(pp);
    Process rep("replay", {bin("recorder"), "--replay", from.string(), "--source", source});
    ASSERT_TRUE(wait_starts(bus, 1, 15.0)) << rep.output();
    const EventMsg e = starts(bus).front();
    EXPECT_FALSE(e.seeds_set) << "the old event has no typed seeds";
    EXPECT_EQ(e.population_seed, 0u);
    EXPECT_EQ(e.trial_seed, 0u);
    EXPECT_EQ(e.participant, 3);
    EXPECT_STREQ(e.mode, "CC");
    EXPECT_STREQ(e.detail, "population_seed=7 trial_seed=99");
    EXPECT_EQ(rep.wait_exit(std::chrono::seconds(20)).value_or(-1), 0) << rep.output();
    // ... and the console still gets the seeds from it.
    EXPECT_TRUE(console->wait_for(kSeedsLine, std::chrono::seconds(10))) << console->output();
    EXPECT_EQ(console->stop(), 0);
  }
  fs::remove_all(dir);
  fs::remove_all(old_dir);
  fs::remove_all(older_dir);
}
