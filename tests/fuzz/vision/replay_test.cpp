// g++ build of the fuzz target, run by CTest: every file of the seed corpus
// (tests/fuzz/vision/corpus and the golden JPEGs of tests/data/vision) goes through
// LLVMFuzzerTestOneInput under each encoding byte, plus truncations and bit flips of
// each. A crash or a broken invariant (the target traps) fails the test.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::vector<std::uint8_t>> corpus() {
  std::vector<std::vector<std::uint8_t>> out;
  for (const char* sub : {"/tests/fuzz/vision/corpus", "/tests/data/vision"}) {
    const std::filesystem::path dir = std::string(COHELM_TEST_SOURCE_DIR) + sub;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().extension() == ".json") continue;
      std::ifstream f(e.path(), std::ios::binary);
      out.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
  }
  return out;
}

int run(std::vector<std::uint8_t> input, std::uint8_t mode) {
  input.insert(input.begin(), mode);
  return LLVMFuzzerTestOneInput(input.data(), input.size());
}

TEST(FuzzReplay, CorpusAndMutationsPassThroughProcess) {
  const auto files = corpus();
  ASSERT_GE(files.size(), 10u);
  std::uint32_t lcg = 12345;
  const auto next = [&lcg] { return lcg = lcg * 1664525u + 1013904223u; };
  int runs = 0;
  for (const auto& f : files) {
    // Corpus files written by run_fuzz.sh already start with the mode byte; the golden
    // JPEGs do not. Both are tried as they are and behind a JPEG mode byte.
    EXPECT_EQ(LLVMFuzzerTestOneInput(f.data(), f.size()), 0);
    for (int mode : {0, 1, 2, 4, 8, 16}) {
      EXPECT_EQ(run(f, static_cast<std::uint8_t>(mode)), 0);
      ++runs;
    }
    for (double keep : {0.5, 0.97}) {
      EXPECT_EQ(
          run({f.begin(), f.begin() + static_cast<std::ptrdiff_t>(keep * static_cast<double>(f.size()))}, 0),
          0);
    }
    for (int k = 0; k < 4; ++k) {
      auto m = f;
      if (m.empty()) break;
      for (int b = 0; b < 3; ++b) m[next() % m.size()] ^= static_cast<std::uint8_t>(1u << (next() % 8));
      EXPECT_EQ(run(m, 0), 0);
      ++runs;
    }
  }
  EXPECT_GT(runs, 100);
}

}  // namespace
