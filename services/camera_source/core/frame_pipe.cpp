#include "services/camera_source/core/frame_pipe.hpp"

#include <cstring>

namespace cohelm::camera_source {

namespace {
std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
}  // namespace

void encode_header(const FrameHeader& h, std::uint8_t out[kFrameHeaderBytes]) {
  put32(out, kFrameMagic);
  put32(out + 4, h.width);
  put32(out + 8, h.height);
  put32(out + 12, 0);
  const auto s = static_cast<std::uint64_t>(h.stamp_ns);
  put32(out + 16, static_cast<std::uint32_t>(s));
  put32(out + 20, static_cast<std::uint32_t>(s >> 32));
}

std::size_t FrameAssembler::feed(std::span<const std::uint8_t> bytes) {
  if (!error_.empty()) return ready_.size();
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  std::size_t off = 0;
  while (buf_.size() - off >= kFrameHeaderBytes) {
    const std::uint8_t* p = buf_.data() + off;
    FrameHeader h;
    h.width = u32(p + 4);
    h.height = u32(p + 8);
    h.stamp_ns = static_cast<std::int64_t>(static_cast<std::uint64_t>(u32(p + 16)) |
                                           (static_cast<std::uint64_t>(u32(p + 20)) << 32));
    if (u32(p) != kFrameMagic || u32(p + 12) != 0 || h.width == 0 || h.height == 0 ||
        h.width > static_cast<std::uint32_t>(kMaxFrameSide) ||
        h.height > static_cast<std::uint32_t>(kMaxFrameSide)) {
      error_ = "bad frame header from the decoder";
      buf_.clear();
      ready_.clear();
      return 0;
    }
    const std::size_t n = static_cast<std::size_t>(h.width) * h.height * 3;
    if (buf_.size() - off < kFrameHeaderBytes + n) break;
    Frame f;
    f.h = h;
    f.bgr.assign(p + kFrameHeaderBytes, p + kFrameHeaderBytes + n);
    ready_.push_back(std::move(f));
    off += kFrameHeaderBytes + n;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(off));
  return ready_.size();
}

bool FrameAssembler::take(FrameHeader& h, std::vector<std::uint8_t>& bgr) {
  if (ready_.empty()) return false;
  h = ready_.front().h;
  bgr.swap(ready_.front().bgr);
  ready_.erase(ready_.begin());
  return true;
}

std::size_t FrameAssembler::drop_all_but_newest() {
  if (ready_.size() <= 1) return 0;
  const std::size_t n = ready_.size() - 1;
  ready_.erase(ready_.begin(), ready_.end() - 1);
  return n;
}

void FrameAssembler::reset() {
  buf_.clear();
  ready_.clear();
  error_.clear();
}

}  // namespace cohelm::camera_source
