// g++ build of the MAVLink fuzz target, run by CTest: every seed of tests/fuzz/mavlink/corpus
// under several chunkings, plus truncations and bit flips of each. A crash or a broken
// invariant (the target traps) fails the test.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int run(std::vector<std::uint8_t> body, std::uint8_t mode) {
  body.insert(body.begin(), mode);
  return LLVMFuzzerTestOneInput(body.data(), body.size());
}

}  // namespace

TEST(MavlinkFuzzReplay, SeedsAndMutationsKeepTheParserInvariants) {
  const std::filesystem::path dir = std::string(COHELM_TEST_SOURCE_DIR) + "/tests/fuzz/mavlink/corpus";
  std::vector<std::vector<std::uint8_t>> seeds;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream f(e.path(), std::ios::binary);
    seeds.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  ASSERT_GE(seeds.size(), 4u);
  std::uint32_t lcg = 99;
  const auto next = [&lcg] { return lcg = lcg * 1664525u + 1013904223u; };
  int runs = 0;
  for (const auto& s : seeds) {
    if (s.empty()) continue;
    EXPECT_EQ(LLVMFuzzerTestOneInput(s.data(), s.size()), 0);
    const std::vector<std::uint8_t> body(s.begin() + 1, s.end());
    for (int mode : {0, 1, 3, 7, 0x80, 0x81, 0x85, 0x9F}) {
      EXPECT_EQ(run(body, static_cast<std::uint8_t>(mode)), 0);
      ++runs;
    }
    for (std::size_t cut = 1; cut < body.size(); cut += 5) {
      EXPECT_EQ(run({body.begin(), body.begin() + static_cast<std::ptrdiff_t>(cut)}, 0x80), 0);
      ++runs;
    }
    for (int k = 0; k < 200; ++k) {
      auto m = body;
      for (int b = 0; b < 1 + static_cast<int>(next() % 4); ++b)
        m[next() % m.size()] ^= static_cast<std::uint8_t>(1u << (next() % 8));
      EXPECT_EQ(run(m, static_cast<std::uint8_t>(next() & 0x9F)), 0);
      ++runs;
    }
  }
  EXPECT_GT(runs, 1000);
}
