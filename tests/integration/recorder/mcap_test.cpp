// The recorder's recording.mcap, made by the real recorder over real DDS on loopback, read
// by independent implementations (tests/mcap/check_mcap.js: @mcap/core with CRC validation,
// Foxglove's omgidl parser and CDR decoder), field for field against what was published on
// every topic; and after a SIGKILL, readable up to its last complete chunk.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/dds/json.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

using namespace cohelm;
using cohelm::testing::bin;
using cohelm::testing::Process;
namespace fs = std::filesystem;

namespace {

std::string env(const char* k) {
  const char* v = std::getenv(k);
  return v != nullptr ? v : "";
}

// Fills every field of a sample with values that differ per field and per sample k, so that
// a decoder that mixes up fields, offsets or alignment cannot match by accident.
struct Fill {
  int k;
  int i{0};
  template <class F>
  void operator()(const char* name, F& f) {
    ++i;
    const double x = k * 100.0 + i + 0.125 * (i % 7) - (i % 2 == 0 ? 1e-3 : 0.0);
    if constexpr (std::is_same_v<F, bool>) {
      f = ((k + i) % 2) == 0;
    } else if constexpr (dds::ReflectedEnum<F>) {
      f = static_cast<F>((k + i) % static_cast<int>(msgs::EnumInfo<F>::names.size()));
    } else if constexpr (std::is_same_v<F, int64_t>) {
      f = std::string_view(name) == "stamp_ns" ? dds::now_ns() : -(int64_t{1} << 40) - k * 1000 - i;
    } else if constexpr (std::is_floating_point_v<F>) {
      f = static_cast<F>((i % 3 == 0 ? -x : x) / 3.0);
    } else if constexpr (std::is_integral_v<F>) {
      f = static_cast<F>((k * 31 + i * 7) % 120 + (std::is_signed_v<F> && i % 2 == 0 ? -60 : 1));
    } else if constexpr (std::is_array_v<F>) {
      const std::string s = std::string(name).substr(0, 3) + std::to_string(k);
      std::snprintf(f, std::extent_v<F>, "%s", s.c_str());
    } else if constexpr (dds::DdsSequence<F>) {
      using E = std::remove_pointer_t<decltype(f._buffer)>;
      const uint32_t n =
          std::is_same_v<E, uint8_t> ? 97u + static_cast<uint32_t>(k) : 1u + static_cast<uint32_t>(k % 3);
      f._buffer = static_cast<E*>(dds_alloc(sizeof(E) * n));
      std::memset(static_cast<void*>(f._buffer), 0, sizeof(E) * n);
      f._length = f._maximum = n;
      f._release = true;
      for (uint32_t j = 0; j < n; ++j) {
        if constexpr (std::is_same_v<E, uint8_t>) {
          f._buffer[j] = static_cast<uint8_t>((j * 13 + static_cast<uint32_t>(k)) & 0xFF);
        } else if constexpr (std::is_arithmetic_v<E>) {
          f._buffer[j] = static_cast<E>(static_cast<int>(j) * 5 - k);
        } else {
          Fill inner{k + static_cast<int>(j) * 10};
          msgs::Reflect<E>::fields(f._buffer[j], inner);
        }
      }
    } else {
      Fill inner{k + i};
      msgs::Reflect<F>::fields(f, inner);
    }
  }
};

class PubBase {
 public:
  virtual ~PubBase() = default;
  virtual bool matched() const = 0;
  virtual bool publish(int k, nlohmann::ordered_json& out) = 0;
};

template <class T>
class Pub final : public PubBase {
 public:
  Pub(const dds::Participant& pp, const std::string& topic, dds::Profile p) : w_(pp, topic, p, {}) {}
  bool matched() const override { return w_.matched() > 0; }
  bool publish(int k, nlohmann::ordered_json& out) override {
    dds::Owned<T> s;
    Fill f{k};
    msgs::Reflect<T>::fields(s.get(), f);
    out.push_back(dds::to_json(s.get()));
    return w_.write(s.get());
  }

 private:
  dds::Writer<T> w_;
};

template <class T>
std::unique_ptr<PubBase> make_pub(const dds::Participant& pp, const std::string& topic, dds::Profile p) {
  return std::make_unique<Pub<T>>(pp, topic, p);
}

std::unique_ptr<PubBase> pub_for(const dds::Participant& pp, const dds::topics::Info& info) {
#define COHELM_PUB(T)                                \
  if (msgs::Reflect<T>::type_name == info.type_name) \
    return make_pub<T>(pp, std::string(info.name), info.profile);
  COHELM_FOR_EACH_TOPIC_TYPE(COHELM_PUB)
#undef COHELM_PUB
  return nullptr;
}

// Runs the independent checker; returns {exit status, per-topic counts it printed}.
std::pair<int, nlohmann::json> check(const fs::path& mcap, const fs::path& expected, bool truncated) {
  std::vector<std::string> argv{env("COHELM_NODE"), env("COHELM_SOURCE_DIR") + "/tests/mcap/check_mcap.js",
                                mcap.string(), expected.string()};
  if (truncated) argv.push_back("--truncated");
  auto [rc, out] = cohelm::testing::run("check_mcap", argv, std::chrono::seconds(120),
                                        {"NODE_PATH=" + env("COHELM_NODE_MODULES")});
  nlohmann::json counts;
  std::istringstream ss(out);
  for (std::string line; std::getline(ss, line);) {
    const auto b = line.find('{');
    if (b != std::string::npos && line.find("\"") != std::string::npos) {
      try {
        counts = nlohmann::json::parse(line.substr(b));
      } catch (const std::exception&) {
      }
    }
  }
  return {rc, counts};
}

// The analysis' own reader (tools/analysis/cohelm_analysis/mcap.py), field for field.
int check_python(const fs::path& mcap, const fs::path& expected) {
  return cohelm::testing::run(
             "analysis_mcap",
             {"/usr/bin/python3", "-m", "cohelm_analysis.mcap", mcap.string(), "--check", expected.string()},
             std::chrono::seconds(120), {"PYTHONPATH=" + env("COHELM_SOURCE_DIR") + "/tools/analysis"})
      .first;
}

}  // namespace

TEST(RecorderMcap, EveryTopicFieldForFieldByIndependentReaders) {
  ASSERT_FALSE(env("COHELM_NODE").empty()) << "node not found: install nodejs";
  const fs::path dir = fs::temp_directory_path() / ("cohelm_mcap_all_" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::map<std::string, nlohmann::ordered_json> sent;
  {
    Process rec("recorder", {bin("recorder"), "--out", dir.string()});
    ASSERT_TRUE(rec.wait_ready());
    dds::Participant pp(dds::resolve_domain(std::nullopt));
    std::vector<std::pair<std::string, std::unique_ptr<PubBase>>> pubs;
    std::size_t n = 0;
    const dds::topics::Info* all = dds::topics::all(n);
    for (std::size_t i = 0; i < n; ++i) pubs.emplace_back(std::string(all[i].name), pub_for(pp, all[i]));
    for (int t = 0; t < 1000; ++t) {
      bool ok = true;
      for (auto& [_, p] : pubs) ok = ok && p->matched();
      if (ok) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (auto& [topic, p] : pubs) ASSERT_TRUE(p->matched()) << topic;
    // The writers see the recorder's readers; the readers' side of discovery can lag behind
    // on a loaded machine (a CI run lost one first sample of one topic: 11 of 12).
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    // 12 rounds at 10 Hz: a few chunks (flush every 0.5 s), every topic in most of them.
    for (int k = 0; k < 12; ++k) {
      for (auto& [topic, p] : pubs) {
        auto& list = sent[topic];
        if (list.is_null()) list = nlohmann::ordered_json::array();
        ASSERT_TRUE(p->publish(k, list)) << topic;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    EXPECT_EQ(rec.stop(), 0);
  }
  nlohmann::ordered_json expected(sent);
  const fs::path exp = dir / "expected.json";
  std::ofstream(exp) << expected.dump();
  ASSERT_TRUE(fs::exists(dir / "recording.mcap"));
  EXPECT_TRUE(fs::exists(dir / "vehicle_state.csv"));  // the CSVs stay beside it
  auto [rc, counts] = check(dir / "recording.mcap", exp, false);
  EXPECT_EQ(rc, 0);
  for (auto& [topic, list] : sent) EXPECT_EQ(counts.value(topic, 0), list.size()) << topic;
  // Python's reader decodes PathMap's sequences too (it reads XCDR2's sequence DHEADER).
  EXPECT_EQ(check_python(dir / "recording.mcap", exp), 0);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(RecorderMcap, SigkillKeepsEveryCompleteChunkReadable) {
  ASSERT_FALSE(env("COHELM_NODE").empty()) << "node not found: install nodejs";
  const fs::path dir = fs::temp_directory_path() / ("cohelm_mcap_kill_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Process rec("recorder", {bin("recorder"), "--out", dir.string()});
  ASSERT_TRUE(rec.wait_ready());
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::topics::Info info = *dds::topics::find(dds::topics::kControlCommand);
  auto p = pub_for(pp, info);
  for (int i = 0; i < 1000 && !p->matched(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(p->matched());
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  const double rate_hz = 50.0;
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < 150; ++k) {  // 3 s
    ASSERT_TRUE(p->publish(k, list));
    next += std::chrono::milliseconds(20);
    std::this_thread::sleep_until(next);
  }
  rec.signal(SIGKILL);
  rec.stop();
  nlohmann::ordered_json expected;
  expected[std::string(dds::topics::kControlCommand)] = list;
  const fs::path exp = dir / "expected.json";
  std::ofstream(exp) << expected.dump();
  auto [rc, counts] = check(dir / "recording.mcap", exp, true);
  EXPECT_EQ(rc, 0);
  const double got = counts.value(std::string(dds::topics::kControlCommand), 0);
  std::printf("sent %zu, readable in recording.mcap after SIGKILL %.0f (lost %.2f s)\n", list.size(), got,
              (static_cast<double>(list.size()) - got) / rate_hz);
  EXPECT_GE(got, static_cast<double>(list.size()) - rate_hz * 1.0);
  if (!HasFailure()) fs::remove_all(dir);
}
