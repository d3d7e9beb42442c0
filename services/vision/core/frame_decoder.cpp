#include "services/vision/core/frame_decoder.hpp"

#include <exception>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace cohelm::vision {
namespace {

bool fail(std::string* reason, const char* why) {
  if (reason != nullptr) *reason = why;
  return false;
}

int be16(std::span<const std::uint8_t> d, std::size_t i) { return (d[i] << 8) | d[i + 1]; }

bool is_sof(std::uint8_t m) {
  // C4 (DHT), C8 (JPG extension) and CC (DAC) share the range but are not frame headers.
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

// A truncated JPEG still "decodes" in libjpeg (the missing rows come out grey), so the
// end-of-image marker is required. Some writers pad after it; allow a few bytes.
bool has_eoi(std::span<const std::uint8_t> d) {
  constexpr std::size_t kMaxTrailing = 32;
  for (std::size_t k = 0; k <= kMaxTrailing && k + 2 <= d.size(); ++k) {
    const std::size_t i = d.size() - 2 - k;
    if (d[i] == 0xFF && d[i + 1] == 0xD9) return true;
  }
  return false;
}

DecodedFrame bad(std::string why) {
  DecodedFrame f;
  f.reason = std::move(why);
  return f;
}

bool dims_ok(int w, int h, const DecodeLimits& lim, std::string& why) {
  if (w < lim.min_width_px || h < lim.min_height_px) {
    why = "frame too small: " + std::to_string(w) + "x" + std::to_string(h);
    return false;
  }
  if (w > lim.max_width_px || h > lim.max_height_px) {
    why = "frame too large: " + std::to_string(w) + "x" + std::to_string(h);
    return false;
  }
  return true;
}

}  // namespace

bool reduces(int width_px, const DecodeLimits& lim, DecodeFor what) {
  if (lim.reduce_above_width_px > 0 && width_px > lim.reduce_above_width_px) return true;
  return what == DecodeFor::kTape && lim.reduce_tape_above_width_px > 0 &&
         width_px > lim.reduce_tape_above_width_px;
}

std::optional<JpegInfo> peek_jpeg(std::span<const std::uint8_t> d, std::string* reason) {
  if (d.size() < 4 || d[0] != 0xFF || d[1] != 0xD8) {
    fail(reason, "not a JPEG (no SOI marker)");
    return std::nullopt;
  }
  std::size_t i = 2;
  while (i < d.size()) {
    if (d[i] != 0xFF) {
      fail(reason, "corrupt JPEG header (marker expected)");
      return std::nullopt;
    }
    while (i < d.size() && d[i] == 0xFF) ++i;  // fill bytes
    if (i >= d.size()) break;
    const std::uint8_t m = d[i++];
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // markers without a length
    if (m == 0xD8 || m == 0xD9 || m == 0xDA || m == 0x00) {
      fail(reason, "corrupt JPEG header (no frame header before the scan)");
      return std::nullopt;
    }
    if (i + 2 > d.size()) break;
    const int len = be16(d, i);
    if (len < 2 || i + static_cast<std::size_t>(len) > d.size()) {
      fail(reason, "corrupt JPEG header (segment length)");
      return std::nullopt;
    }
    if (is_sof(m)) {
      if (len < 8) {
        fail(reason, "corrupt JPEG frame header");
        return std::nullopt;
      }
      JpegInfo info;
      const int precision = d[i + 2];
      info.height_px = be16(d, i + 3);
      info.width_px = be16(d, i + 5);
      info.components = d[i + 7];
      info.progressive = (m == 0xC2 || m == 0xC6 || m == 0xCA || m == 0xCE);
      const bool huffman = (m == 0xC0 || m == 0xC1 || m == 0xC2);
      if (!huffman) {
        fail(reason, "unsupported JPEG coding (lossless, hierarchical or arithmetic)");
        return std::nullopt;
      }
      if (precision != 8) {
        fail(reason, "unsupported JPEG sample precision");
        return std::nullopt;
      }
      if (info.components != 1 && info.components != 3) {
        fail(reason, "unsupported JPEG component count");
        return std::nullopt;
      }
      if (info.height_px == 0 || info.width_px == 0) {
        fail(reason, "JPEG header declares a zero dimension");
        return std::nullopt;
      }
      return info;
    }
    i += static_cast<std::size_t>(len);
  }
  fail(reason, "truncated JPEG header (no frame header)");
  return std::nullopt;
}

DecodedFrame decode_frame(const FrameView& frame, const DecodeLimits& lim, cv::Mat* reuse, DecodeFor what) {
  const std::span<const std::uint8_t> d = frame.data;
  if (d.empty()) return bad("empty frame");
  if (d.size() > lim.max_bytes) return bad("frame exceeds max_bytes: " + std::to_string(d.size()));
  std::string why;
  try {
    DecodedFrame out;
    switch (frame.encoding) {
      case Encoding::kJpeg: {
        const std::optional<JpegInfo> info = peek_jpeg(d, &why);
        if (!info) return bad(why);
        if (!dims_ok(info->width_px, info->height_px, lim, why)) return bad(why);
        if ((frame.width_px != 0 && frame.width_px != info->width_px) ||
            (frame.height_px != 0 && frame.height_px != info->height_px)) {
          return bad("JPEG size differs from the declared frame size");
        }
        if (info->progressive && !lim.allow_progressive) return bad("progressive JPEG not allowed");
        if (!has_eoi(d)) return bad("truncated JPEG (no end-of-image marker)");
        const cv::_InputArray in(d.data(), static_cast<int>(d.size()));
        const bool reduce = reduces(info->width_px, lim, what);
        const bool gray = info->components == 1 || what == DecodeFor::kTags;
        const int mode = gray ? (reduce ? cv::IMREAD_REDUCED_GRAYSCALE_2 : cv::IMREAD_GRAYSCALE)
                              : (reduce ? cv::IMREAD_REDUCED_COLOR_2 : cv::IMREAD_COLOR);
        cv::Mat img;
        if (reuse != nullptr) {
          cv::imdecode(in, mode, reuse);
          img = *reuse;
        } else {
          img = cv::imdecode(in, mode);
        }
        if (img.empty()) return bad("JPEG decoder failed");
        out.scale = reduce ? 2 : 1;
        // libjpeg's scaled output rounds up.
        if (img.cols != (info->width_px + out.scale - 1) / out.scale ||
            img.rows != (info->height_px + out.scale - 1) / out.scale) {
          return bad("decoded size differs from the JPEG header");
        }
        out.width_px = info->width_px;
        out.height_px = info->height_px;
        (gray ? out.gray : out.bgr) = std::move(img);
        break;
      }
      case Encoding::kGray8:
      case Encoding::kBgr8: {
        if (!dims_ok(frame.width_px, frame.height_px, lim, why)) return bad(why);
        const std::size_t channels = frame.encoding == Encoding::kBgr8 ? 3u : 1u;
        const std::size_t expect =
            static_cast<std::size_t>(frame.width_px) * static_cast<std::size_t>(frame.height_px) * channels;
        if (d.size() != expect) {
          return bad("raw frame has " + std::to_string(d.size()) + " bytes, expected " +
                     std::to_string(expect));
        }
        // The core only reads pixels, so borrowing the caller's bytes is safe and saves a copy.
        void* px = const_cast<std::uint8_t*>(d.data());
        cv::Mat img(frame.height_px, frame.width_px, channels == 3 ? CV_8UC3 : CV_8UC1, px);
        out.width_px = frame.width_px;
        out.height_px = frame.height_px;
        if (reduces(frame.width_px, lim, what) && frame.width_px % 2 == 0 && frame.height_px % 2 == 0) {
          cv::Mat small;
          cv::resize(img, small, cv::Size(frame.width_px / 2, frame.height_px / 2), 0, 0, cv::INTER_AREA);
          img = small;
          out.scale = 2;
        }
        (channels == 3 ? out.bgr : out.gray) = img;
        break;
      }
      default:
        return bad("unknown encoding");
    }
    out.ok = true;
    return out;
  } catch (const std::exception& e) {
    return bad(std::string("decoder exception: ") + e.what());
  } catch (...) {
    return bad("decoder exception");
  }
}

}  // namespace cohelm::vision
