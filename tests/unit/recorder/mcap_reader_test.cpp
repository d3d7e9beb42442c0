// The MCAP reader the replay uses: it reads back what the writer wrote, reads a file cut at
// any byte up to its last complete chunk without reading out of bounds, and refuses garbage.
#include "services/recorder/core/mcap_reader.hpp"

#include <gtest/gtest.h>

#include "services/recorder/core/mcap_writer.hpp"

using namespace cohelm::recorder;

namespace {
std::string sample_file(std::vector<std::size_t>* chunk_ends = nullptr) {
  mcap::Writer w("", "t");
  const uint16_t s = w.add_schema("m::T", "omgidl", "struct T { int32 a; };");
  const uint16_t a = w.add_channel(s, "x/a", "cdr");
  const uint16_t b = w.add_channel(s, "x/b", "cdr");
  std::string file;
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 5; ++i) {
      std::string d = std::to_string(c * 5 + i);
      d.insert(d.begin(), 'm');
      w.add_message(i % 2 == 0 ? a : b, static_cast<uint32_t>(c * 5 + i + 1),
                    100u + static_cast<uint64_t>(c * 5 + i), 50, d.data(), d.size());
    }
    w.close_chunk();
    file += w.pending();
    w.pending().clear();
    if (chunk_ends != nullptr) chunk_ends->push_back(file.size());
  }
  w.finish();
  return file + w.pending();
}
}  // namespace

TEST(McapReader, ReadsBackWhatTheWriterWrote) {
  const mcap::ReadResult r = mcap::read(sample_file());
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.error, "");
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_EQ(r.channels.at(1).topic, "x/b");
  EXPECT_EQ(r.channels.at(1).schema_name, "m::T");
  EXPECT_EQ(r.channels.at(1).schema_encoding, "omgidl");
  EXPECT_EQ(r.channels.at(1).message_encoding, "cdr");
  ASSERT_EQ(r.messages.size(), 15u);
  for (std::size_t i = 0; i < 15; ++i) {
    EXPECT_EQ(r.messages[i].data.substr(1), std::to_string(i));
    EXPECT_EQ(r.messages[i].log_time_ns, 100u + i);
    EXPECT_EQ(r.messages[i].publish_time_ns, 50u);
    EXPECT_EQ(r.messages[i].sequence, i + 1);
    EXPECT_EQ(r.messages[i].channel_id, i % 5 % 2 == 0 ? 0 : 1);
  }
}

TEST(McapReader, ACutFileReadsUpToItsLastCompleteChunk) {
  std::vector<std::size_t> ends;
  const std::string file = sample_file(&ends);
  std::size_t last = 0;
  for (std::size_t cut = 0; cut < file.size(); ++cut) {
    const mcap::ReadResult r = mcap::read(file.substr(0, cut));
    EXPECT_FALSE(r.complete) << cut;
    std::size_t whole = 0;
    for (std::size_t e : ends) whole += cut >= e ? 1u : 0u;
    // A chunk counts once its record is whole (its MessageIndex records may still be cut):
    // never a partial chunk, never less than the chunks flushed before the cut.
    EXPECT_EQ(r.messages.size() % 5, 0u) << cut;
    EXPECT_GE(r.messages.size(), whole * 5) << cut;
    EXPECT_LE(r.messages.size(), std::min<std::size_t>(whole * 5 + 5, 15)) << cut;
    EXPECT_GE(r.messages.size(), last) << cut;
    last = r.messages.size();
  }
}

TEST(McapReader, RefusesGarbageWithAReason) {
  EXPECT_NE(mcap::read("").error, "");
  EXPECT_NE(mcap::read("not an mcap file at all").error, "");
  std::string file = sample_file();
  file[file.size() / 3] ^= 0x5A;  // inside the first chunks: CRC or framing catches it
  const mcap::ReadResult r = mcap::read(file);
  EXPECT_FALSE(r.complete && r.messages.size() == 15 && r.error.empty());
}
