// What one UDP datagram on the camera port is: an RTP packet of H.264 (RFC 3550 header,
// RFC 6184 payload) or not, and which NAL units it carries. Pure; no allocation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace cohelm::camera_source {

struct RtpInfo {
  bool valid{false};    ///< RTP version 2, the expected payload type, an H.264 payload we can read
  const char* why{""};  ///< when not valid: what is wrong (static text)
  std::uint8_t payload_type{0};
  bool marker{false};  ///< last packet of an access unit (a frame)
  std::uint16_t seq{0};
  std::uint32_t timestamp{0};  ///< 90 kHz
  std::uint32_t ssrc{0};
  bool has_sps{false};  ///< NAL type 7 (in a single NAL, a STAP-A or the start of an FU-A)
  bool has_pps{false};  ///< NAL type 8
  bool has_idr{false};  ///< NAL type 5 (a keyframe slice)
};

/// Inspects a datagram. expected_pt: the stream's dynamic payload type (BlueOS: 96).
RtpInfo inspect_rtp(std::span<const std::uint8_t> d, std::uint8_t expected_pt);

}  // namespace cohelm::camera_source
