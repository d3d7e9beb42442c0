#include "services/recorder/core/mcap_reader.hpp"

#include <cstring>

#include "services/recorder/core/mcap_writer.hpp"

namespace cohelm::recorder::mcap {

namespace {

// A bounds-checked little-endian cursor over [p, end).
struct Cursor {
  const unsigned char* p;
  const unsigned char* end;
  bool ok{true};
  std::size_t left() const { return static_cast<std::size_t>(end - p); }
  uint64_t uint(int n) {
    if (!ok || left() < static_cast<std::size_t>(n)) {
      ok = false;
      return 0;
    }
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
    p += n;
    return v;
  }
  std::string bytes(uint64_t n) {
    if (!ok || left() < n) {
      ok = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n));
    p += n;
    return s;
  }
  std::string str() { return bytes(uint(4)); }
};

struct Reader {
  ReadResult r;
  std::map<uint16_t, std::pair<std::string, std::string>> schemas;  // id -> (name, encoding)

  // One record's content; false when the content is malformed.
  bool record(uint8_t op, Cursor c) {
    switch (static_cast<Op>(op)) {
      case Op::Schema: {
        const auto id = static_cast<uint16_t>(c.uint(2));
        std::string name = c.str();
        std::string enc = c.str();
        if (!c.ok) return false;
        schemas[id] = {name, enc};
        return true;
      }
      case Op::Channel: {
        ReadChannel ch;
        ch.id = static_cast<uint16_t>(c.uint(2));
        ch.schema_id = static_cast<uint16_t>(c.uint(2));
        ch.topic = c.str();
        ch.message_encoding = c.str();
        if (!c.ok) return false;
        auto s = schemas.find(ch.schema_id);
        if (s != schemas.end()) {
          ch.schema_name = s->second.first;
          ch.schema_encoding = s->second.second;
        }
        r.channels.emplace(ch.id, ch);
        return true;
      }
      case Op::Message: {
        ReadMessage m;
        m.channel_id = static_cast<uint16_t>(c.uint(2));
        m.sequence = static_cast<uint32_t>(c.uint(4));
        m.log_time_ns = c.uint(8);
        m.publish_time_ns = c.uint(8);
        if (!c.ok) return false;
        m.data = c.bytes(c.left());
        r.messages.push_back(std::move(m));
        return true;
      }
      case Op::Chunk: {
        c.uint(8);
        c.uint(8);
        const uint64_t size = c.uint(8);
        const auto crc = static_cast<uint32_t>(c.uint(4));
        const std::string compression = c.str();
        const uint64_t n = c.uint(8);
        if (!c.ok || n > c.left()) return false;
        if (!compression.empty()) {
          r.error = "chunk compression '" + compression + "' is not supported";
          return false;
        }
        if (n != size || (crc != 0 && crc32(c.p, n) != crc)) {
          r.error = "chunk CRC or size mismatch";
          return false;
        }
        return records(Cursor{c.p, c.p + n}, false);
      }
      default:
        return true;  // indexes, statistics, ...: not needed to read messages
    }
  }

  // A run of records; at top level a cut final record ends reading without error.
  bool records(Cursor c, bool top) {
    while (c.left() > 0) {
      if (top && c.left() >= 8 && std::memcmp(c.p, kMagic, 8) == 0 && c.left() == 8) {
        c.p += 8;
        break;
      }
      const auto op = static_cast<uint8_t>(c.uint(1));
      const uint64_t len = c.uint(8);
      if (!c.ok || len > c.left()) {
        if (top) {
          r.error = "file cut inside a record (read up to the last complete one)";
          return true;
        }
        return false;
      }
      if (!record(op, Cursor{c.p, c.p + len})) {
        if (r.error.empty()) r.error = "malformed record (opcode " + std::to_string(op) + ")";
        return false;
      }
      if (top && static_cast<Op>(op) == Op::Footer) r.complete = c.left() == len + 8;
      c.p += len;
    }
    return true;
  }
};

}  // namespace

ReadResult read(const std::string& bytes) {
  Reader rd;
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 || std::memcmp(b, kMagic, 8) != 0) {
    rd.r.error = "not an MCAP file (no magic)";
    return rd.r;
  }
  rd.records(Cursor{b + 8, b + bytes.size()}, true);
  if (rd.r.complete && !rd.r.error.empty()) rd.r.complete = false;
  return rd.r;
}

}  // namespace cohelm::recorder::mcap
