#include "services/recorder/core/mcap_writer.hpp"

#include <array>
#include <stdexcept>

namespace cohelm::recorder::mcap {

namespace {

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

// Little-endian field encoders of the specification's primitive types.
void u8(std::string& b, uint8_t v) { b.push_back(static_cast<char>(v)); }
void u16(std::string& b, uint16_t v) {
  for (int i = 0; i < 2; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void u32(std::string& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void u64(std::string& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void str(std::string& b, const std::string& s) {
  u32(b, static_cast<uint32_t>(s.size()));
  b += s;
}

// A whole record: opcode, content length, content.
std::string record(Op op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  u8(r, static_cast<uint8_t>(op));
  u64(r, content.size());
  r += content;
  return r;
}

}  // namespace

uint32_t crc32(const void* data, std::size_t n, uint32_t crc) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = ~crc;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return ~c;
}

Writer::Writer(const std::string& profile, const std::string& library) {
  emit(std::string(reinterpret_cast<const char*>(kMagic), sizeof(kMagic)));
  std::string h;
  str(h, profile);
  str(h, library);
  emit(record(Op::Header, h));
}

void Writer::emit(const std::string& bytes) {
  out_ += bytes;
  offset_ += bytes.size();
  if (!finished_) data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (finished_) throw std::logic_error("mcap: add_schema after finish");
  const uint16_t id = next_schema_++;
  std::string c;
  u16(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);
  schemas_.push_back(record(Op::Schema, c));
  emit(schemas_.back());
  return id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  if (finished_) throw std::logic_error("mcap: add_channel after finish");
  const uint16_t id = next_channel_++;
  std::string c;
  u16(c, id);
  u16(c, schema_id);
  str(c, topic);
  str(c, message_encoding);
  std::string m;
  for (const auto& [k, v] : metadata) {
    str(m, k);
    str(m, v);
  }
  str(c, m);
  channels_.push_back(record(Op::Channel, c));
  emit(channels_.back());
  return id;
}

void Writer::add_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                         uint64_t publish_time_ns, const void* data, std::size_t size) {
  if (finished_) throw std::logic_error("mcap: add_message after finish");
  if (chunk_.empty() || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (chunk_.empty() || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  u8(chunk_, static_cast<uint8_t>(Op::Message));
  u64(chunk_, 2 + 4 + 8 + 8 + size);
  u16(chunk_, channel_id);
  u32(chunk_, sequence);
  u64(chunk_, log_time_ns);
  u64(chunk_, publish_time_ns);
  chunk_.append(static_cast<const char*>(data), size);
  ++message_count_;
  ++per_channel_[channel_id];
}

void Writer::close_chunk() {
  if (chunk_.empty()) return;
  const uint64_t chunk_start = offset_;
  std::string c;
  u64(c, chunk_start_ns_);
  u64(c, chunk_end_ns_);
  u64(c, chunk_.size());  // uncompressed size
  u32(c, crc32(chunk_.data(), chunk_.size()));
  str(c, "");  // compression: none
  u64(c, chunk_.size());
  c += chunk_;
  const std::string chunk_record = record(Op::Chunk, c);
  emit(chunk_record);

  const uint64_t index_start = offset_;
  std::string offsets;  // Map<channel id, file offset of its MessageIndex>
  for (const auto& [channel, entries] : chunk_index_) {
    u16(offsets, channel);
    u64(offsets, offset_);
    std::string mi;
    u16(mi, channel);
    std::string list;
    for (const auto& [t, off] : entries) {
      u64(list, t);
      u64(list, off);
    }
    str(mi, list);
    emit(record(Op::MessageIndex, mi));
  }
  std::string ci;
  u64(ci, chunk_start_ns_);
  u64(ci, chunk_end_ns_);
  u64(ci, chunk_start);
  u64(ci, chunk_record.size());
  str(ci, offsets);
  u64(ci, offset_ - index_start);
  str(ci, "");
  u64(ci, chunk_.size());  // compressed size = uncompressed: no compression
  u64(ci, chunk_.size());
  chunk_indexes_.push_back(record(Op::ChunkIndex, ci));
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::finish() {
  if (finished_) return;
  close_chunk();
  std::string de;
  u32(de, data_crc_);
  emit(record(Op::DataEnd, de));
  finished_ = true;

  // Summary section: one group per record kind, each located by a SummaryOffset.
  const uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<Op, uint64_t, uint64_t>> groups;
  auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = summary_start + summary.size();
    for (const auto& r : records) summary += r;
    groups.emplace_back(op, start, summary_start + summary.size() - start);
  };
  group(Op::Schema, schemas_);
  group(Op::Channel, channels_);
  std::string st;
  u64(st, message_count_);
  u16(st, static_cast<uint16_t>(schemas_.size()));
  u32(st, static_cast<uint32_t>(channels_.size()));
  u32(st, 0);  // attachments
  u32(st, 0);  // metadata
  u32(st, static_cast<uint32_t>(chunk_indexes_.size()));
  u64(st, start_ns_);
  u64(st, end_ns_);
  std::string counts;
  for (const auto& [channel, n] : per_channel_) {
    u16(counts, channel);
    u64(counts, n);
  }
  str(st, counts);
  group(Op::Statistics, {record(Op::Statistics, st)});
  group(Op::ChunkIndex, chunk_indexes_);

  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    std::string so;
    u8(so, static_cast<uint8_t>(op));
    u64(so, start);
    u64(so, length);
    summary += record(Op::SummaryOffset, so);
  }
  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC.
  std::string footer;
  u8(footer, static_cast<uint8_t>(Op::Footer));
  u64(footer, 8 + 8 + 4);
  u64(footer, summary_start);
  u64(footer, summary_offset_start);
  uint32_t crc = crc32(summary.data(), summary.size());
  crc = crc32(footer.data(), footer.size(), crc);
  u32(footer, crc);
  emit(summary);
  emit(footer);
  emit(std::string(reinterpret_cast<const char*>(kMagic), sizeof(kMagic)));
}

}  // namespace cohelm::recorder::mcap
