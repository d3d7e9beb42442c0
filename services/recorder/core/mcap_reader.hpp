// Reads back what mcap::Writer writes (and any MCAP file with uncompressed chunks): schemas,
// channels and messages in file order. Pure; tolerant of a file cut by a crash (it stops at
// the last complete record and says so) and never reads out of bounds on garbage.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cohelm::recorder::mcap {

struct ReadChannel {
  uint16_t id{0};
  uint16_t schema_id{0};
  std::string topic;
  std::string message_encoding;
  std::string schema_name;      ///< from the channel's schema ("" if none)
  std::string schema_encoding;  ///< e.g. "omgidl"
};

struct ReadMessage {
  uint16_t channel_id{0};
  uint32_t sequence{0};
  uint64_t log_time_ns{0};
  uint64_t publish_time_ns{0};
  std::string data;
};

struct ReadResult {
  std::map<uint16_t, ReadChannel> channels;
  std::vector<ReadMessage> messages;  ///< in file order
  bool complete{false};               ///< the file ended with a footer and the magic
  std::string error;                  ///< why reading stopped early ("" when it did not)
};

/// Parses a whole file's bytes. Messages of chunks with a compression other than "" are an
/// error (reading stops there); records this reader does not need are skipped.
ReadResult read(const std::string& bytes);

}  // namespace cohelm::recorder::mcap
