// The frames the decoder process (camera_decoder) writes to its stdout and camera_source
// reads: a 24-byte header {magic "CSF1", width, height, 0 (uint32 each, little endian),
// stamp_ns (int64: CLOCK_REALTIME when the frame left the decoder)} then width*height*3
// bytes of BGR. FrameAssembler turns the byte stream back into frames and refuses a bad
// header (the stream is then unusable: the decoder is restarted). Pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cohelm::camera_source {

inline constexpr std::uint32_t kFrameMagic = 0x31465343;  // "CSF1"
inline constexpr std::size_t kFrameHeaderBytes = 24;
inline constexpr int kMaxFrameSide = 8192;

struct FrameHeader {
  std::uint32_t width{0};
  std::uint32_t height{0};
  std::int64_t stamp_ns{0};
};

/// The header's bytes.
void encode_header(const FrameHeader& h, std::uint8_t out[kFrameHeaderBytes]);

class FrameAssembler {
 public:
  /// Appends bytes. Returns the number of complete frames now available (take them with
  /// take()); on a bad header sets error() and drops everything buffered.
  std::size_t feed(std::span<const std::uint8_t> bytes);
  /// Moves the oldest complete frame out: header and BGR pixels. False if none.
  bool take(FrameHeader& h, std::vector<std::uint8_t>& bgr);
  /// Drops all but the newest complete frame (a slow reader keeps up); returns how many.
  std::size_t drop_all_but_newest();
  const std::string& error() const { return error_; }
  void reset();

 private:
  struct Frame {
    FrameHeader h;
    std::vector<std::uint8_t> bgr;
  };
  std::vector<std::uint8_t> buf_;
  std::vector<Frame> ready_;
  std::string error_;
};

}  // namespace cohelm::camera_source
