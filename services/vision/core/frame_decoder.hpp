// Turns the bytes of a camera frame (idl/camera.idl: JPEG, GRAY8 or BGR8) into an
// OpenCV image, refusing anything that breaks the configured limits BEFORE any pixel
// buffer is allocated: a JPEG's dimensions are read from its SOF header first, so a
// small file that declares a huge image cannot exhaust memory. Never throws.
// Free functions, thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <opencv2/core.hpp>

namespace cohelm::vision {

/// Mirrors camera::Encoding.
enum class Encoding : std::uint8_t {
  kJpeg = 0,   ///< a JPEG file (baseline or extended sequential, 8-bit)
  kGray8 = 1,  ///< width * height bytes, row-major
  kBgr8 = 2,   ///< width * height * 3 bytes, row-major, B G R
};

/// A frame as received. The bytes are borrowed: they must outlive the call that takes
/// the view (and, for raw encodings, any image that decode_frame returns from them).
struct FrameView {
  std::span<const std::uint8_t> data;
  Encoding encoding{Encoding::kJpeg};
  int width_px{0};   ///< declared width, px (for JPEG: 0 = take it from the header)
  int height_px{0};  ///< declared height, px (for JPEG: 0 = take it from the header)
};

/// Hard limits checked before decoding.
struct DecodeLimits {
  int max_width_px{4096};           ///< default 4096, range 16..16384, px
  int max_height_px{4096};          ///< default 4096, range 16..16384, px
  int min_width_px{16};             ///< default 16, range 1..max, px: smaller frames carry no usable path
  int min_height_px{16};            ///< default 16, range 1..max, px
  std::size_t max_bytes{8u << 20};  ///< default 8 MiB, range 1 KiB..256 MiB, bytes of one frame
  bool allow_progressive{false};    ///< default false: progressive JPEGs cost many passes to decode
  /// Frames wider than this are decoded at half size (JPEG DCT scaling, or an area
  /// average of raw frames with even sizes): a 1280x720 frame then costs what a 640x360
  /// one does, and the tape still spans ~13 px. Default 960, 0 = never, px.
  int reduce_above_width_px{960};
  /// Issue 13: the tape of frames wider than this (and not wider than reduce_above_width_px)
  /// is measured on a half-size decode (DecodeFor::kTape; the tags run on it too unless
  /// VisionConfig::tag_full_size_decode). At 640x480 the half-size colour decode costs 0.6
  /// of the full one, and the tape, measured on the colour between pixels, is as accurate.
  /// Default 480, 0 = never, px.
  int reduce_tape_above_width_px{480};
};

/// Width and height read from a JPEG header.
struct JpegInfo {
  int width_px{0};
  int height_px{0};
  int components{0};  ///< 1 (gray) or 3 (colour)
  bool progressive{false};
};

/// Parses the JPEG marker chain up to the first SOF segment. Returns nullopt and sets
/// *reason (when given) if the data is not a well-formed JPEG header.
std::optional<JpegInfo> peek_jpeg(std::span<const std::uint8_t> data, std::string* reason = nullptr);

/// Which image of the frame decode_frame() makes.
enum class DecodeFor : std::uint8_t {
  kAll = 0,   ///< one image for the tape and the tags
  kTape = 1,  ///< the tape detector's image
  kTags = 2,  ///< the tag detector's image (gray when the frame is a JPEG)
};

/// Whether decode_frame() decodes a frame of this width for `what` at half size (raw frames
/// also need even sizes).
bool reduces(int width_px, const DecodeLimits& limits, DecodeFor what);

/// A decoded frame: exactly one of bgr / gray is non-empty when ok.
struct DecodedFrame {
  bool ok{false};
  std::string reason;  ///< why not ok
  cv::Mat bgr;         ///< CV_8UC3 (JPEG colour or BGR8; BGR8 borrows the input bytes)
  cv::Mat gray;        ///< CV_8UC1 (grayscale JPEG or GRAY8; GRAY8 borrows the input bytes)
  int width_px{0};     ///< size of the frame as sent, px (the image may be reduced)
  int height_px{0};
  int scale{1};  ///< the image is the frame reduced by this factor (1 or 2)
};

/// Validates and decodes one frame. Catches every exception from OpenCV.
/// reuse (optional, owned by the caller): a JPEG is decoded into this image, whose buffer is
/// kept from frame to frame when the size does not change (no allocation and no fresh pages
/// per frame); the returned image then shares it, so it is valid until the next call with
/// the same reuse.
/// what: the image for the tape and the tags (reduce_above_width_px), the tape's image
/// (reduce_tape_above_width_px too), or the tags' (reduce_above_width_px; a colour JPEG is
/// decoded straight to gray).
DecodedFrame decode_frame(const FrameView& frame, const DecodeLimits& limits, cv::Mat* reuse = nullptr,
                          DecodeFor what = DecodeFor::kAll);

}  // namespace cohelm::vision
