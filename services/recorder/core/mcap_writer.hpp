// A writer of MCAP files (https://mcap.dev/spec, major version 0), pure: it produces the
// file's bytes in order and the caller appends them to the file.
//
// Layout written: magic, Header, then in the data section every Schema and Channel as it is
// added, then one Chunk (compression "" = none) with its MessageIndex records per
// close_chunk(); finish() adds DataEnd, the summary section (Schemas, Channels, Statistics,
// ChunkIndexes), the summary offset section, the Footer and the magic.
//
// Crash safety: bytes leave the writer only as whole records and chunks leave it only when
// closed, so a file cut after any flush of pending() is a valid MCAP prefix: a streaming
// reader reads it up to its last complete chunk (there is just no summary to seek with).
//
// Not thread-safe; one writer per file. Times are ns (the recorder: CLOCK_REALTIME).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cohelm::recorder::mcap {

/// CRC-32 (ISO-HDLC, the zlib/MCAP one) of n bytes, continuing from crc (0 to start).
uint32_t crc32(const void* data, std::size_t n, uint32_t crc = 0);

/// The 8 magic bytes that start and end every MCAP file.
inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

/// Record opcodes of the specification.
enum class Op : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Statistics = 0x0B,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

class Writer {
 public:
  /// Starts the file: magic and Header(profile, library) are pending at once.
  Writer(const std::string& profile, const std::string& library);

  /// Registers a schema (e.g. encoding "omgidl", data = IDL text); returns its id (1, 2, ...).
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Registers a channel on schema_id; returns its id (0, 1, ...).
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Adds a message to the open chunk (data copied). log/publish time in ns.
  void add_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                   const void* data, std::size_t size);
  /// Closes the open chunk (when it holds a message): the Chunk and its MessageIndex records
  /// become pending.
  void close_chunk();
  /// Closes the chunk and writes DataEnd, summary, summary offsets, Footer and magic. After it,
  /// nothing more may be added.
  void finish();

  /// Bytes produced and not yet taken: append them to the file in order, then clear().
  std::string& pending() { return out_; }
  /// Uncompressed bytes of message records in the open chunk.
  std::size_t open_chunk_bytes() const { return chunk_.size(); }
  uint64_t message_count() const { return message_count_; }
  uint32_t chunk_count() const { return static_cast<uint32_t>(chunk_indexes_.size()); }
  bool finished() const { return finished_; }

 private:
  void emit(const std::string& bytes);  // to out_, counting offset and data-section CRC

  std::string out_;
  uint64_t offset_{0};                 // bytes emitted since the start of the file
  uint32_t data_crc_{0};               // CRC of everything emitted before DataEnd
  std::vector<std::string> schemas_;   // whole Schema records, for the summary
  std::vector<std::string> channels_;  // whole Channel records, for the summary
  uint16_t next_schema_{1};
  uint16_t next_channel_{0};
  // The open chunk.
  std::string chunk_;
  uint64_t chunk_start_ns_{0};
  uint64_t chunk_end_ns_{0};
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::vector<std::string> chunk_indexes_;                                      // whole ChunkIndex records
  // Statistics.
  uint64_t message_count_{0};
  uint64_t start_ns_{0};
  uint64_t end_ns_{0};
  std::map<uint16_t, uint64_t> per_channel_;
  bool finished_{false};
};

}  // namespace cohelm::recorder::mcap
