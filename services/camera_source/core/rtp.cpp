#include "services/camera_source/core/rtp.hpp"

namespace cohelm::camera_source {

namespace {

void note_nal(std::uint8_t type, RtpInfo& r) {
  if (type == 7) r.has_sps = true;
  if (type == 8) r.has_pps = true;
  if (type == 5) r.has_idr = true;
}

RtpInfo bad(RtpInfo r, const char* why) {
  r.valid = false;
  r.why = why;
  return r;
}

}  // namespace

RtpInfo inspect_rtp(std::span<const std::uint8_t> d, std::uint8_t expected_pt) {
  RtpInfo r;
  if (d.size() < 13) return bad(r, "shorter than an RTP header and one payload byte");
  if ((d[0] >> 6) != 2) return bad(r, "not RTP version 2");
  const bool padding = (d[0] & 0x20) != 0;
  const bool extension = (d[0] & 0x10) != 0;
  const std::size_t csrc = d[0] & 0x0f;
  r.marker = (d[1] & 0x80) != 0;
  r.payload_type = d[1] & 0x7f;
  r.seq = static_cast<std::uint16_t>((d[2] << 8) | d[3]);
  r.timestamp = (static_cast<std::uint32_t>(d[4]) << 24) | (d[5] << 16) | (d[6] << 8) | d[7];
  r.ssrc = (static_cast<std::uint32_t>(d[8]) << 24) | (d[9] << 16) | (d[10] << 8) | d[11];
  if (r.payload_type != expected_pt) return bad(r, "another RTP payload type");
  std::size_t off = 12 + 4 * csrc;
  if (extension) {
    if (d.size() < off + 4) return bad(r, "truncated RTP header extension");
    off += 4 + 4 * static_cast<std::size_t>((d[off + 2] << 8) | d[off + 3]);
  }
  std::size_t end = d.size();
  if (padding) {
    const std::size_t pad = d[end - 1];
    if (pad == 0 || pad > end) return bad(r, "bad RTP padding");
    end -= pad;
  }
  if (off >= end) return bad(r, "no payload");
  const std::uint8_t nal = d[off];
  if ((nal & 0x80) != 0) return bad(r, "H.264 forbidden bit set");
  const std::uint8_t type = nal & 0x1f;
  if (type >= 1 && type <= 23) {
    note_nal(type, r);
  } else if (type == 24) {  // STAP-A: [size16][NAL]...
    std::size_t p = off + 1;
    while (p + 2 <= end) {
      const std::size_t n = (d[p] << 8) | d[p + 1];
      p += 2;
      if (n == 0 || p + n > end) return bad(r, "truncated STAP-A");
      note_nal(d[p] & 0x1f, r);
      p += n;
    }
    if (p != end) return bad(r, "truncated STAP-A");
  } else if (type == 28) {  // FU-A: [indicator][header: S E R type]
    if (off + 2 > end) return bad(r, "truncated FU-A");
    if ((d[off + 1] & 0x80) != 0) note_nal(d[off + 1] & 0x1f, r);
  } else {
    return bad(r, "an H.264 packetisation we do not read (not single NAL, STAP-A or FU-A)");
  }
  r.valid = true;
  return r;
}

}  // namespace cohelm::camera_source
