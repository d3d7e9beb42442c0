// The recorder writes what crosses the bus, flushes at least once a second so that a
// SIGKILL loses at most a second of it, and replays a recording back onto the bus.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/dds/csv.hpp"
#include "common/dds/json.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

using namespace cohelm;
using cohelm::testing::bin;
using cohelm::testing::Process;
namespace fs = std::filesystem;

namespace {
std::size_t data_rows(const fs::path& csv) {
  std::ifstream f(csv);
  std::size_t n = 0;
  for (std::string line; std::getline(f, line);) n += line.empty() ? 0u : 1u;
  return n > 0 ? n - 1 : 0;
}
}  // namespace

TEST(Recorder, SigkillLosesAtMostOneSecond) {
  const fs::path dir = fs::temp_directory_path() / ("cohelm_rec_kill_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Process rec("recorder", {bin("recorder"), "--out", dir.string()});
  ASSERT_TRUE(rec.wait_ready());
  // This process publishes at 50 Hz and counts what it sent before the kill.
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Writer<cohelm_control_VelocityCommand> w(pp, std::string(dds::topics::kControlCommand),
                                                dds::Profile::Command, {});
  for (int i = 0; i < 300 && w.matched() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(w.matched(), 0);
  cohelm_control_VelocityCommand c{};
  const double rate_hz = 50.0;
  int sent = 0;
  auto next = std::chrono::steady_clock::now();
  for (; sent < 150; ++sent) {  // 3 s
    c.stamp_ns = dds::now_ns();
    c.seq = static_cast<uint32_t>(sent);
    ASSERT_TRUE(w.write(c));
    next += std::chrono::milliseconds(20);
    std::this_thread::sleep_until(next);
  }
  rec.signal(SIGKILL);
  rec.stop();
  const std::size_t rows = data_rows(dir / "control_command.csv");
  std::printf("sent %d, on disk after SIGKILL %zu (lost %zu = %.2f s)\n", sent, rows,
              static_cast<std::size_t>(sent) - rows,
              (static_cast<double>(sent) - static_cast<double>(rows)) / rate_hz);
  EXPECT_GE(static_cast<double>(rows), sent - rate_hz * 1.0);
  EXPECT_LE(rows, static_cast<std::size_t>(sent));
  // The last column is the writer's DDS source timestamp: taken by dds_write after this
  // process stamped the sample, before the recorder received it (one clock, one machine).
  std::ifstream f(dir / "control_command.csv");
  std::string line;
  std::vector<std::string> header, cells;
  ASSERT_TRUE(std::getline(f, line) && dds::csv::split(line, header));
  ASSERT_EQ(header.back(), "src_ns");
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t recv_i = col("recv_ns"), stamp_i = col("stamp_ns"), src_i = header.size() - 1;
  ASSERT_LT(stamp_i, header.size());
  std::size_t checked = 0;
  while (std::getline(f, line)) {
    if (!dds::csv::split(line, cells) || cells.size() != header.size()) continue;  // the row cut by SIGKILL
    const long long recv = std::stoll(cells[recv_i]), stamp = std::stoll(cells[stamp_i]),
                    src = std::stoll(cells[src_i]);
    EXPECT_GE(src, stamp) << line;
    EXPECT_LT(src - stamp, 50'000'000LL) << line;  // within 50 ms of the stamp
    EXPECT_GE(recv, src) << line;
    ++checked;
  }
  EXPECT_GE(checked + 1, rows);
  fs::remove_all(dir);
}

TEST(Recorder, RecordsAndReplaysFieldForField) {
  const fs::path dir = fs::temp_directory_path() / ("cohelm_rec_replay_" + std::to_string(getpid()));
  fs::remove_all(dir);
  {
    Process rec("recorder", {bin("recorder"), "--out", dir.string(), "--meta", "seed=42"});
    ASSERT_TRUE(rec.wait_ready());
    Process pub(
        "pub",
        {bin("cohelm-topic"), "pub", "vision/path", "--json",
         R"({"valid":true,"e2_m":0.125,"e3_rad":-0.25,"rho_1_m":-1.5,"tag_ids":[3,7],"status":"OBS_OK"})",
         "--count", "20", "--rate", "50", "--wait-match", "10", "--delay", "0.5"});
    ASSERT_EQ(pub.wait_exit(std::chrono::seconds(20)).value_or(-1), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(rec.stop(), 0);
  }
  EXPECT_EQ(data_rows(dir / "vision_path.csv"), 20u);
  std::ifstream meta(dir / "meta.json");
  const auto m = nlohmann::json::parse(meta);
  EXPECT_EQ(m["annotations"]["seed"], "42");
  EXPECT_EQ(m["samples"]["vision/path"], 20);

  dds::Participant pp(dds::resolve_domain(std::nullopt));
  // From recording.mcap (the samples as received) and from the CSVs: the same samples.
  for (const char* source : {"mcap", "csv"}) {
    SCOPED_TRACE(source);
    dds::Reader<cohelm_perception_PathObservation> r(pp, "vision/path", dds::Profile::Command, {}, true);
    Process rep("replay",
                {bin("recorder"), "--replay", dir.string(), "--rate-factor", "2", "--source", source});
    int got = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (got < 20 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
      if (!r.wait(std::chrono::milliseconds(100))) continue;
      r.take_each([&](const cohelm_perception_PathObservation& s, const dds_sample_info_t&) {
        ++got;
        EXPECT_TRUE(s.valid);
        EXPECT_DOUBLE_EQ(s.e2_m, 0.125);
        EXPECT_DOUBLE_EQ(s.e3_rad, -0.25);
        EXPECT_DOUBLE_EQ(s.rho_1_m, -1.5);
        ASSERT_EQ(s.tag_ids._length, 2u);
        EXPECT_EQ(s.tag_ids._buffer[1], 7);
        // Replayed stamps are shifted to now (within a second), not the recording's time.
        EXPECT_LT(std::abs(static_cast<double>(dds::now_ns() - s.stamp_ns)) * 1e-9, 1.0);
      });
    }
    EXPECT_EQ(got, 20);
    EXPECT_EQ(rep.wait_exit(std::chrono::seconds(20)).value_or(-1), 0);
  }
  fs::remove_all(dir);
}
