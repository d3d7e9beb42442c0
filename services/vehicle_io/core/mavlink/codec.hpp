// MAVLink framing: encoding (v2, payload truncation, sequence numbers) and a bounded,
// resynchronising parser (v2 and v1 frames) for the messages of messages.hpp.
//
// v2 frame: STX 0xFD, len, incompat_flags, compat_flags, seq, sysid, compid, msgid (3 bytes
// LE), payload[len], CRC (2 bytes LE), [signature 13 bytes when incompat_flags & 1].
// v1 frame: STX 0xFE, len, seq, sysid, compid, msgid, payload[len], CRC.
// The CRC covers everything after STX up to the payload's end, then the message's CRC_EXTRA.
//
// Parser rules (each rejection is reported to FrameSink::on_error and counted):
// - bytes before a start byte are garbage; a frame that fails its CRC, declares a payload
//   longer than its message allows, or arrives with unknown incompat flags is rejected and
//   the search restarts at the byte after its start byte, so a corrupted or fake start
//   cannot swallow the real frames behind it;
// - a frame of a message id we do not know is skipped whole (a real autopilot sends many
//   messages we do not use), reported as kUnknownMessage, when the byte after it is a start
//   byte or the datagram ends there; otherwise (its CRC cannot be checked) it is taken for
//   a fake start byte and the search goes on at the next byte;
// - a signed frame (incompat flag 1) is rejected whole, kSigned: we do not implement
//   signing, so we cannot authenticate it, and we say so rather than trust it;
// - payloads shorter than the message's length are zero-extended (v2 truncation).
// The parser holds at most one frame plus one byte; it never allocates after
// construction. Not thread-safe (one owner).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "services/vehicle_io/core/mavlink/messages.hpp"

namespace cohelm::vehicle_io::mavlink {

inline constexpr std::uint8_t kStxV2 = 0xFD;
inline constexpr std::uint8_t kStxV1 = 0xFE;
inline constexpr std::size_t kHeaderV2 = 10;
inline constexpr std::size_t kHeaderV1 = 6;
inline constexpr std::size_t kSignatureLen = 13;
inline constexpr std::uint8_t kIncompatSigned = 0x01;
inline constexpr std::size_t kMaxFrame = kHeaderV2 + kMaxPayload + 2 + kSignatureLen;  ///< 280 bytes

/// Who sends: our system and component ids.
struct Endpoint {
  std::uint8_t sysid{255};
  std::uint8_t compid{190};  ///< MAV_COMP_ID_MISSIONPLANNER, what GCSs use
};

/// One decoded frame. The payload is zero-extended to kMaxPayload.
struct Frame {
  std::uint8_t version{2};
  std::uint8_t seq{0};
  std::uint8_t sysid{0};
  std::uint8_t compid{0};
  std::uint32_t msgid{0};
  std::uint8_t wire_len{0};  ///< payload bytes on the wire (before zero-extension)
  const MessageDef* def{nullptr};
  Payload payload{};

  /// The payload as message M (M::kId must equal msgid; the caller checks).
  template <class M>
  M as() const {
    M m;
    Reader r(payload);
    m.unpack(r);
    return m;
  }
};

/// Encodes one v2 frame of message id `msgid` whose full (max_len) payload is `payload`,
/// truncating trailing zero bytes (at least one byte stays, as the spec requires) into
/// `out`. Returns the frame's length; 0 when msgid is not in the table.
std::size_t encode_v2(const Endpoint& from, std::uint8_t seq, std::uint32_t msgid,
                      std::span<const std::uint8_t> payload, std::span<std::uint8_t, kMaxFrame> out);

/// Stateful encoder: one sequence counter per link, incremented per frame (wraps at 256).
class Encoder {
 public:
  explicit Encoder(Endpoint from) : from_(from) {}
  template <class M>
  std::size_t encode(const M& m, std::span<std::uint8_t, kMaxFrame> out) {
    Payload p;
    Writer w(p);
    m.pack(w);
    return encode_v2(from_, seq_++, M::kId, std::span<const std::uint8_t>(p.data(), w.size()), out);
  }
  const Endpoint& from() const { return from_; }
  std::uint8_t next_seq() const { return seq_; }

 private:
  Endpoint from_;
  std::uint8_t seq_{0};
};

enum class ParseError : std::uint8_t {
  kGarbage = 0,        ///< a run of bytes outside any frame (its length in ParseFault::bytes)
  kBadCrc,             ///< checksum mismatch
  kOversized,          ///< payload longer than the message's maximum
  kUnknownMessage,     ///< a message id not in our table (skipped whole)
  kSigned,             ///< a signed v2 frame; signing is not implemented, so rejected
  kIncompatibleFlags,  ///< incompat flags other than signing: we cannot read the frame
  kTruncated,          ///< the datagram ended inside a frame
};
inline constexpr std::size_t kParseErrorCount = 7;
const char* to_string(ParseError e);

struct ParseFault {
  ParseError error{ParseError::kGarbage};
  std::uint32_t msgid{0};  ///< where the header was read, else 0
  std::uint8_t sysid{0};
  std::uint8_t compid{0};
  std::size_t bytes{0};  ///< bytes dropped
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void on_frame(const Frame& f) = 0;
  virtual void on_error(const ParseFault& fault) = 0;
};

struct ParserStats {
  std::uint64_t frames{0};
  std::array<std::uint64_t, kParseErrorCount> errors{};  ///< indexed by ParseError
  std::uint64_t garbage_bytes{0};
  std::uint64_t error(ParseError e) const { return errors[static_cast<std::size_t>(e)]; }
};

class Parser {
 public:
  /// Feeds bytes; every complete frame or rejection goes to `sink` as it is found.
  void feed(std::span<const std::uint8_t> data, FrameSink& sink);
  /// The datagram (or stream) ended: a partial frame is reported as kTruncated, and what
  /// follows its start byte is searched again, so nothing stays buffered.
  void end_of_datagram(FrameSink& sink);
  const ParserStats& stats() const { return stats_; }
  std::size_t buffered() const { return n_; }

 private:
  void drain(FrameSink& sink, bool at_end);
  void drop(std::size_t k);
  void fault(FrameSink& sink, ParseError e, std::size_t bytes);
  void flush_garbage(FrameSink& sink);

  std::array<std::uint8_t, kMaxFrame + 1> buf_{};  ///< one frame plus the byte after it
  std::size_t n_{0};
  std::size_t garbage_run_{0};  ///< garbage bytes not yet reported
  ParserStats stats_;
  Frame frame_;
};

}  // namespace cohelm::vehicle_io::mavlink
