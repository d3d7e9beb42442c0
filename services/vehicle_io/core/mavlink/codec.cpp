#include "services/vehicle_io/core/mavlink/codec.hpp"

#include <algorithm>
#include <cstring>

#include "services/vehicle_io/core/mavlink/crc.hpp"

namespace cohelm::vehicle_io::mavlink {

const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::kGarbage:
      return "garbage";
    case ParseError::kBadCrc:
      return "bad_crc";
    case ParseError::kOversized:
      return "oversized";
    case ParseError::kUnknownMessage:
      return "unknown_message";
    case ParseError::kSigned:
      return "signed_frame_rejected";
    case ParseError::kIncompatibleFlags:
      return "incompatible_flags";
    case ParseError::kTruncated:
      return "truncated";
  }
  return "?";
}

std::size_t encode_v2(const Endpoint& from, std::uint8_t seq, std::uint32_t msgid,
                      std::span<const std::uint8_t> payload, std::span<std::uint8_t, kMaxFrame> out) {
  const MessageDef* def = find_message(msgid);
  if (def == nullptr) return 0;
  std::size_t len = std::min<std::size_t>(payload.size(), def->max_len);
  while (len > 1 && payload[len - 1] == 0) --len;  // v2 truncation; one byte always stays
  if (len == 0) len = 1;                           // an empty span still sends one zero byte
  out[0] = kStxV2;
  out[1] = static_cast<std::uint8_t>(len);
  out[2] = 0;  // incompat flags: unsigned
  out[3] = 0;  // compat flags
  out[4] = seq;
  out[5] = from.sysid;
  out[6] = from.compid;
  out[7] = static_cast<std::uint8_t>(msgid & 0xFF);
  out[8] = static_cast<std::uint8_t>((msgid >> 8) & 0xFF);
  out[9] = static_cast<std::uint8_t>((msgid >> 16) & 0xFF);
  for (std::size_t i = 0; i < len; ++i) out[kHeaderV2 + i] = i < payload.size() ? payload[i] : 0;
  std::uint16_t crc =
      crc_accumulate(std::span<const std::uint8_t>(out.data() + 1, kHeaderV2 - 1 + len), kCrcInit);
  crc = crc_accumulate(def->crc_extra, crc);
  out[kHeaderV2 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  out[kHeaderV2 + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return kHeaderV2 + len + 2;
}

void Parser::feed(std::span<const std::uint8_t> data, FrameSink& sink) {
  for (const std::uint8_t b : data) {
    if (n_ == 0 && b != kStxV2 && b != kStxV1) {
      ++garbage_run_;
      continue;
    }
    flush_garbage(sink);
    buf_[n_++] = b;
    drain(sink, false);
  }
  flush_garbage(sink);
}

void Parser::flush_garbage(FrameSink& sink) {
  if (garbage_run_ == 0) return;
  const std::size_t run = garbage_run_;
  garbage_run_ = 0;
  stats_.garbage_bytes += run;
  ++stats_.errors[static_cast<std::size_t>(ParseError::kGarbage)];
  ParseFault f;
  f.bytes = run;
  sink.on_error(f);
}

void Parser::end_of_datagram(FrameSink& sink) {
  drain(sink, true);
  if (n_ > 0) fault(sink, ParseError::kTruncated, n_);
  // Search what followed the start byte: a fake start may hide a whole frame behind it.
  while (n_ > 0) {
    drop(1);
    drain(sink, true);
  }
  flush_garbage(sink);
}

void Parser::drop(std::size_t k) {
  k = std::min(k, n_);
  std::memmove(buf_.data(), buf_.data() + k, n_ - k);
  n_ -= k;
}

void Parser::fault(FrameSink& sink, ParseError e, std::size_t bytes) {
  ++stats_.errors[static_cast<std::size_t>(e)];
  ParseFault f;
  f.error = e;
  f.bytes = bytes;
  if (n_ >= kHeaderV2 && buf_[0] == kStxV2) {
    f.sysid = buf_[5];
    f.compid = buf_[6];
    f.msgid = static_cast<std::uint32_t>(buf_[7] | (buf_[8] << 8) | (buf_[9] << 16));
  } else if (n_ >= kHeaderV1 && buf_[0] == kStxV1) {
    f.sysid = buf_[3];
    f.compid = buf_[4];
    f.msgid = buf_[5];
  }
  sink.on_error(f);
}

void Parser::drain(FrameSink& sink, bool at_end) {
  while (n_ > 0) {
    if (buf_[0] != kStxV2 && buf_[0] != kStxV1) {
      const auto* stx = std::find_if(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(n_),
                                     [](std::uint8_t b) { return b == kStxV2 || b == kStxV1; });
      const auto skip = static_cast<std::size_t>(stx - buf_.begin());
      garbage_run_ += skip;
      drop(skip);
      if (n_ > 0) flush_garbage(sink);
      continue;
    }
    const bool v2 = buf_[0] == kStxV2;
    const std::size_t header = v2 ? kHeaderV2 : kHeaderV1;
    if (n_ < header) return;
    const std::size_t len = buf_[1];
    const std::uint8_t incompat = v2 ? buf_[2] : 0;
    const bool is_signed = (incompat & kIncompatSigned) != 0;
    const std::size_t total = header + len + 2 + (is_signed ? kSignatureLen : 0);
    if (n_ < total) return;

    const std::uint32_t msgid =
        v2 ? static_cast<std::uint32_t>(buf_[7] | (buf_[8] << 8) | (buf_[9] << 16)) : buf_[5];
    const MessageDef* def = find_message(msgid);
    if (def == nullptr) {
      // Without a CRC_EXTRA the CRC cannot tell a real frame from a fake start. A real one
      // is followed by the next start byte or the end of the datagram: wait for that byte.
      if (n_ == total && !at_end) return;
      if (n_ == total || buf_[total] == kStxV2 || buf_[total] == kStxV1) {
        fault(sink, ParseError::kUnknownMessage, total);
        drop(total);
      } else {
        ++garbage_run_;
        drop(1);
      }
      continue;
    }
    if (len > def->max_len) {
      fault(sink, ParseError::kOversized, 1);
      drop(1);
      continue;
    }
    std::uint16_t crc =
        crc_accumulate(std::span<const std::uint8_t>(buf_.data() + 1, header - 1 + len), kCrcInit);
    crc = crc_accumulate(def->crc_extra, crc);
    const std::uint16_t wire_crc =
        static_cast<std::uint16_t>(buf_[header + len] | (buf_[header + len + 1] << 8));
    if (crc != wire_crc) {
      fault(sink, ParseError::kBadCrc, 1);
      drop(1);
      continue;
    }
    if ((incompat & ~kIncompatSigned) != 0) {
      fault(sink, ParseError::kIncompatibleFlags, total);
      drop(total);
      continue;
    }
    if (is_signed) {
      fault(sink, ParseError::kSigned, total);
      drop(total);
      continue;
    }
    frame_.version = v2 ? 2 : 1;
    frame_.seq = v2 ? buf_[4] : buf_[2];
    frame_.sysid = v2 ? buf_[5] : buf_[3];
    frame_.compid = v2 ? buf_[6] : buf_[4];
    frame_.msgid = msgid;
    frame_.wire_len = static_cast<std::uint8_t>(len);
    frame_.def = def;
    frame_.payload.fill(0);
    std::memcpy(frame_.payload.data(), buf_.data() + header, len);
    ++stats_.frames;
    drop(total);
    sink.on_frame(frame_);
  }
}

}  // namespace cohelm::vehicle_io::mavlink
