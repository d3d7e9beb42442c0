// The MCAP writer, byte for byte on small files, and the structure of larger ones (record
// framing, chunk and message index offsets, CRCs). The npm reader checks the same files
// independently in tests/mcap.
#include "services/recorder/core/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace cohelm::recorder;

namespace {

// Expected bytes, spelled out field by field (little endian, as the specification says).
struct Bytes {
  std::string b;
  Bytes& u8(uint8_t v) {
    b.push_back(static_cast<char>(v));
    return *this;
  }
  Bytes& le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  Bytes& raw(const std::string& s) {
    b += s;
    return *this;
  }
};

uint64_t get(const std::string& s, std::size_t at, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

const std::string kMagicStr("\x89MCAP0\r\n", 8);

// The Footer record: its CRC covers the summary and summary offsets, then the footer up to it.
std::string footer(const std::string& summary, uint64_t summary_start, uint64_t offsets_start) {
  Bytes f;
  f.u8(0x02).le(20, 8).le(summary_start, 8).le(offsets_start, 8);
  uint32_t crc = mcap::crc32(summary.data(), summary.size());
  crc = mcap::crc32(f.b.data(), f.b.size(), crc);
  f.le(crc, 4);
  return f.b;
}

}  // namespace

TEST(McapCrc, MatchesTheCheckValue) {
  // CRC-32/ISO-HDLC check value of "123456789".
  EXPECT_EQ(mcap::crc32("123456789", 9), 0xCBF43926u);
  // Continuation gives the same as one pass.
  EXPECT_EQ(mcap::crc32("6789", 4, mcap::crc32("12345", 5)), 0xCBF43926u);
  EXPECT_EQ(mcap::crc32("", 0), 0u);
}

TEST(McapWriter, EmptyFileByteForByte) {
  mcap::Writer w("", "x");
  w.finish();
  Bytes e;
  e.raw(kMagicStr);
  e.u8(0x01).le(9, 8).le(0, 4).le(1, 4).raw("x");  // Header: profile "", library "x"
  const uint32_t data_crc = mcap::crc32(e.b.data(), e.b.size());
  e.u8(0x0F).le(4, 8).le(data_crc, 4);  // DataEnd
  const uint64_t summary_start = e.b.size();
  Bytes s;
  // Statistics: nothing recorded.
  s.u8(0x0B).le(8 + 2 + 4 + 4 + 4 + 4 + 8 + 8 + 4, 8).le(0, 8).le(0, 2).le(0, 4).le(0, 4).le(0, 4).le(0, 4);
  s.le(0, 8).le(0, 8).le(0, 4);
  const uint64_t offsets_start = summary_start + s.b.size();
  s.u8(0x0E).le(17, 8).u8(0x0B).le(summary_start, 8).le(offsets_start - summary_start, 8);
  e.raw(s.b).raw(footer(s.b, summary_start, offsets_start)).raw(kMagicStr);
  EXPECT_EQ(w.pending(), e.b);
}

TEST(McapWriter, OneMessageByteForByte) {
  mcap::Writer w("p", "l");
  const uint16_t sid = w.add_schema("m::T", "omgidl", "struct T { int32 a; };");
  const uint16_t cid = w.add_channel(sid, "a/b", "cdr", {{"k", "v"}});
  EXPECT_EQ(sid, 1);
  EXPECT_EQ(cid, 0);
  const std::string payload("\x00\x01\x00\x00\x2a\x00\x00\x00", 8);
  w.add_message(cid, 7, 1000, 900, payload.data(), payload.size());
  w.close_chunk();

  Bytes e;
  e.raw(kMagicStr);
  e.u8(0x01).le(10, 8).le(1, 4).raw("p").le(1, 4).raw("l");
  const std::string idl = "struct T { int32 a; };";
  Bytes schema;
  schema.u8(0x03)
      .le(2 + 4 + 4 + 4 + 6 + 4 + idl.size(), 8)
      .le(1, 2)
      .le(4, 4)
      .raw("m::T")
      .le(6, 4)
      .raw("omgidl");
  schema.le(idl.size(), 4).raw(idl);
  e.raw(schema.b);
  Bytes channel;
  channel.u8(0x04)
      .le(2 + 2 + 4 + 3 + 4 + 3 + 4 + 10, 8)
      .le(0, 2)
      .le(1, 2)
      .le(3, 4)
      .raw("a/b")
      .le(3, 4)
      .raw("cdr");
  channel.le(10, 4).le(1, 4).raw("k").le(1, 4).raw("v");
  e.raw(channel.b);
  Bytes msg;
  msg.u8(0x05).le(2 + 4 + 8 + 8 + 8, 8).le(0, 2).le(7, 4).le(1000, 8).le(900, 8).raw(payload);
  const uint64_t chunk_start = e.b.size();
  Bytes chunk;
  chunk.u8(0x06).le(8 + 8 + 8 + 4 + 4 + 8 + msg.b.size(), 8).le(1000, 8).le(1000, 8).le(msg.b.size(), 8);
  chunk.le(mcap::crc32(msg.b.data(), msg.b.size()), 4).le(0, 4).le(msg.b.size(), 8).raw(msg.b);
  e.raw(chunk.b);
  const uint64_t index_start = e.b.size();
  Bytes mi;
  mi.u8(0x07).le(2 + 4 + 16, 8).le(0, 2).le(16, 4).le(1000, 8).le(0, 8);  // message at offset 0
  e.raw(mi.b);
  ASSERT_EQ(w.pending(), e.b);
  w.pending().clear();

  // The summary repeats schema and channel and indexes the chunk.
  w.finish();
  Bytes t;
  const uint32_t data_crc = mcap::crc32(e.b.data(), e.b.size());
  t.u8(0x0F).le(4, 8).le(data_crc, 4);
  const uint64_t summary_start = e.b.size() + t.b.size();
  Bytes s;
  s.raw(schema.b);
  const uint64_t channels_at = summary_start + s.b.size();
  s.raw(channel.b);
  const uint64_t stats_at = summary_start + s.b.size();
  s.u8(0x0B)
      .le(8 + 2 + 4 + 4 + 4 + 4 + 8 + 8 + 4 + 10, 8)
      .le(1, 8)
      .le(1, 2)
      .le(1, 4)
      .le(0, 4)
      .le(0, 4)
      .le(1, 4);
  s.le(1000, 8).le(1000, 8).le(10, 4).le(0, 2).le(1, 8);
  const uint64_t chunkidx_at = summary_start + s.b.size();
  s.u8(0x08).le(8 + 8 + 8 + 8 + 4 + 10 + 8 + 4 + 8 + 8, 8).le(1000, 8).le(1000, 8).le(chunk_start, 8);
  s.le(chunk.b.size(), 8).le(10, 4).le(0, 2).le(index_start, 8).le(mi.b.size(), 8).le(0, 4);
  s.le(msg.b.size(), 8).le(msg.b.size(), 8);
  const uint64_t offsets_start = summary_start + s.b.size();
  s.u8(0x0E).le(17, 8).u8(0x03).le(summary_start, 8).le(channels_at - summary_start, 8);
  s.u8(0x0E).le(17, 8).u8(0x04).le(channels_at, 8).le(stats_at - channels_at, 8);
  s.u8(0x0E).le(17, 8).u8(0x0B).le(stats_at, 8).le(chunkidx_at - stats_at, 8);
  s.u8(0x0E).le(17, 8).u8(0x08).le(chunkidx_at, 8).le(offsets_start - chunkidx_at, 8);
  t.raw(s.b).raw(footer(s.b, summary_start, offsets_start)).raw(kMagicStr);
  EXPECT_EQ(w.pending(), t.b);
  EXPECT_TRUE(w.finished());
  EXPECT_THROW(w.add_message(0, 1, 1, 1, "", 0), std::logic_error);
}

TEST(McapWriter, EmptyChunksAreNotWritten) {
  mcap::Writer w("", "");
  const std::size_t head = w.pending().size();
  w.close_chunk();
  w.close_chunk();
  EXPECT_EQ(w.pending().size(), head);
  EXPECT_EQ(w.chunk_count(), 0u);
}

// Every prefix the writer hands out ends on a record boundary, so a file cut after any flush
// is readable up to its last chunk; and the indexes point where they say.
TEST(McapWriter, FlushedPrefixesEndOnRecordsAndIndexesPointRight) {
  mcap::Writer w("", "t");
  const uint16_t s = w.add_schema("m::T", "omgidl", "struct T { int32 a; };");
  const uint16_t a = w.add_channel(s, "a", "cdr");
  const uint16_t b = w.add_channel(s, "b", "cdr");
  std::string file;
  std::vector<std::size_t> cuts;
  uint64_t t = 5000;
  for (int chunk = 0; chunk < 4; ++chunk) {
    for (int i = 0; i < 10 + chunk; ++i) {
      const std::string d(static_cast<std::size_t>(i + 3), static_cast<char>(i));
      w.add_message(i % 3 == 0 ? b : a, static_cast<uint32_t>(i), t, t - 1, d.data(), d.size());
      t += 10;
    }
    w.close_chunk();
    file += w.pending();
    w.pending().clear();
    cuts.push_back(file.size());
  }
  w.finish();
  file += w.pending();
  EXPECT_EQ(w.chunk_count(), 4u);
  EXPECT_EQ(w.message_count(), 10u + 11u + 12u + 13u);

  // Walk the records of the data section: each cut is on a boundary.
  std::size_t at = 8, chunks = 0;
  std::vector<std::size_t> boundaries;
  while (at < file.size() - 8) {
    const auto op = static_cast<uint8_t>(file[at]);
    const uint64_t len = get(file, at + 1, 8);
    if (op == 0x06) {
      ++chunks;
      // The chunk's CRC covers its records.
      const uint64_t size = get(file, at + 9 + 16, 8);
      const auto crc = static_cast<uint32_t>(get(file, at + 9 + 24, 4));
      const std::size_t recs = at + 9 + 8 + 8 + 8 + 4 + 4 + 8;
      EXPECT_EQ(crc, mcap::crc32(file.data() + recs, size));
    }
    at += 9 + len;
    boundaries.push_back(at);
    if (op == 0x0F) break;
  }
  EXPECT_EQ(chunks, 4u);
  for (std::size_t c : cuts)
    EXPECT_NE(std::find(boundaries.begin(), boundaries.end(), c), boundaries.end()) << c;

  // Footer -> summary; every ChunkIndex points at a Chunk record and its MessageIndexes.
  const std::size_t footer = file.size() - 8 - 29;
  ASSERT_EQ(static_cast<uint8_t>(file[footer]), 0x02);
  std::size_t p = get(file, footer + 9, 8);
  const std::size_t offsets_start = get(file, footer + 17, 8);
  int indexes = 0;
  while (p < offsets_start) {
    const auto op = static_cast<uint8_t>(file[p]);
    const uint64_t len = get(file, p + 1, 8);
    if (op == 0x08) {
      ++indexes;
      const std::size_t chunk_at = get(file, p + 9 + 16, 8);
      EXPECT_EQ(static_cast<uint8_t>(file[chunk_at]), 0x06);
      EXPECT_EQ(get(file, p + 9 + 24, 8), get(file, chunk_at + 1, 8) + 9);  // chunk_length
      const std::size_t map_len = get(file, p + 9 + 32, 4);
      EXPECT_EQ(map_len, 2u * 10u);  // both channels in every chunk
      for (std::size_t m = 0; m < map_len; m += 10) {
        const std::size_t mi_at = get(file, p + 9 + 36 + m + 2, 8);
        EXPECT_EQ(static_cast<uint8_t>(file[mi_at]), 0x07);
        // Each entry's offset points at a Message record of that channel inside the chunk.
        const std::size_t recs = chunk_at + 9 + 8 + 8 + 8 + 4 + 4 + 8;
        const auto channel = static_cast<uint16_t>(get(file, mi_at + 9, 2));
        const std::size_t n = get(file, mi_at + 11, 4) / 16;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t off = get(file, mi_at + 15 + 16 * k + 8, 8);
          EXPECT_EQ(static_cast<uint8_t>(file[recs + off]), 0x05);
          EXPECT_EQ(get(file, recs + off + 9, 2), channel);
          EXPECT_EQ(get(file, recs + off + 15, 8), get(file, mi_at + 15 + 16 * k, 8));  // log time
        }
      }
    }
    p += 9 + len;
  }
  EXPECT_EQ(indexes, 4);
}
