// Frame decoding under hard limits: every malformed input is a BAD_FRAME with a reason,
// decided before any large allocation.
#include <chrono>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "services/vision/core/frame_decoder.hpp"
#include "services/vision/core/vision_pipeline.hpp"
#include "test_support.hpp"

namespace cohelm::vision {
namespace {

using test::to_jpeg;

cv::Mat test_image(int w = 640, int h = 480) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(225, 205, 180));
  cv::line(img, {w / 2, 0}, {w / 2 + 20, h - 1}, cv::Scalar(40, 40, 210), 27);
  return img;
}

// Offset of the SOF0 segment's marker in a JPEG, or npos.
std::size_t find_sof(const std::vector<std::uint8_t>& j) {
  for (std::size_t i = 2; i + 1 < j.size(); ++i) {
    if (j[i] == 0xFF && j[i + 1] == 0xC0) return i;
  }
  return std::string::npos;
}

TEST(PeekJpeg, ReadsTheFrameHeader) {
  const auto j = to_jpeg(test_image(320, 200));
  const auto info = peek_jpeg(j);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->width_px, 320);
  EXPECT_EQ(info->height_px, 200);
  EXPECT_EQ(info->components, 3);
  EXPECT_FALSE(info->progressive);
}

TEST(DecodeFrame, JpegRoundTripKeepsSizeAndContent) {
  const cv::Mat img = test_image();
  const auto j = to_jpeg(img, 95);
  const DecodedFrame f = decode_frame(test::jpeg_view(j), DecodeLimits{});
  ASSERT_TRUE(f.ok) << f.reason;
  ASSERT_EQ(f.bgr.cols, 640);
  ASSERT_EQ(f.bgr.rows, 480);
  cv::Mat diff;
  cv::absdiff(f.bgr, img, diff);
  EXPECT_LT(cv::mean(diff)[0], 3.0);
}

TEST(DecodeFrame, GrayJpegComesBackGray) {
  cv::Mat g;
  cv::cvtColor(test_image(), g, cv::COLOR_BGR2GRAY);
  const auto j = to_jpeg(g);
  const DecodedFrame f = decode_frame(test::jpeg_view(j), DecodeLimits{});
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_TRUE(f.bgr.empty());
  EXPECT_EQ(f.gray.type(), CV_8UC1);
}

// Issue 13: the tape's image of a 640x480 frame is decoded at half size, the tags' at full
// size and straight to gray; 1280x720 frames are halved for both (reduce_above_width_px).
TEST(DecodeFrame, TheTapesImageIsHalfSizeAndTheTagsKeepTheFullSize) {
  const cv::Mat img = test_image();
  const auto j = to_jpeg(img, 95);
  const DecodeLimits lim;
  const DecodedFrame all = decode_frame(test::jpeg_view(j), lim, nullptr, DecodeFor::kAll);
  const DecodedFrame tape = decode_frame(test::jpeg_view(j), lim, nullptr, DecodeFor::kTape);
  const DecodedFrame tags = decode_frame(test::jpeg_view(j), lim, nullptr, DecodeFor::kTags);
  ASSERT_TRUE(all.ok && tape.ok && tags.ok);
  EXPECT_EQ(all.scale, 1);
  EXPECT_EQ(all.bgr.cols, 640);
  EXPECT_EQ(tape.scale, 2);
  EXPECT_EQ(tape.bgr.cols, 320);
  EXPECT_EQ(tape.bgr.rows, 240);
  EXPECT_EQ(tape.width_px, 640);
  EXPECT_EQ(tags.scale, 1);
  EXPECT_TRUE(tags.bgr.empty());
  EXPECT_EQ(tags.gray.cols, 640);
  EXPECT_TRUE(reduces(640, lim, DecodeFor::kTape));
  EXPECT_FALSE(reduces(640, lim, DecodeFor::kTags));
  EXPECT_FALSE(reduces(480, lim, DecodeFor::kTape));
  // The same choice for raw frames (an area average).
  const DecodedFrame raw = decode_frame(test::bgr_view(img), lim, nullptr, DecodeFor::kTape);
  ASSERT_TRUE(raw.ok);
  EXPECT_EQ(raw.scale, 2);
  EXPECT_EQ(raw.bgr.cols, 320);
  // 0: never.
  DecodeLimits never = lim;
  never.reduce_tape_above_width_px = 0;
  EXPECT_EQ(decode_frame(test::jpeg_view(j), never, nullptr, DecodeFor::kTape).bgr.cols, 640);
  // Wider than reduce_above_width_px: halved for the tags as well.
  cv::Mat hd;
  cv::resize(img, hd, cv::Size(1280, 720));
  const auto jhd = to_jpeg(hd, 90);
  const DecodedFrame hd_tags = decode_frame(test::jpeg_view(jhd), lim, nullptr, DecodeFor::kTags);
  ASSERT_TRUE(hd_tags.ok);
  EXPECT_EQ(hd_tags.scale, 2);
  EXPECT_EQ(hd_tags.gray.cols, 640);
  EXPECT_EQ(decode_frame(test::jpeg_view(jhd), lim, nullptr, DecodeFor::kTape).scale, 2);
}

TEST(DecodeFrame, RejectsEmptyTruncatedAndNonJpeg) {
  const auto j = to_jpeg(test_image());
  const DecodeLimits lim;
  EXPECT_FALSE(decode_frame(FrameView{{}, Encoding::kJpeg, 0, 0}, lim).ok);

  for (double frac : {0.999, 0.9, 0.5, 0.1, 0.01}) {
    std::vector<std::uint8_t> cut(
        j.begin(), j.begin() + static_cast<std::ptrdiff_t>(frac * static_cast<double>(j.size())));
    const DecodedFrame f = decode_frame(test::jpeg_view(cut), lim);
    EXPECT_FALSE(f.ok) << "kept " << frac;
    EXPECT_FALSE(f.reason.empty());
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", test_image(), png);
  const DecodedFrame f = decode_frame(test::jpeg_view(png), lim);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("not a JPEG"), std::string::npos) << f.reason;
}

TEST(DecodeFrame, HugeHeaderDimensionsAreRejectedBeforeDecoding) {
  auto j = to_jpeg(test_image(64, 64));
  const std::size_t sof = find_sof(j);
  ASSERT_NE(sof, std::string::npos);
  // SOF0: FF C0 len(2) precision(1) height(2) width(2): declare 65000 x 65000.
  j[sof + 5] = 0xFD;
  j[sof + 6] = 0xE8;
  j[sof + 7] = 0xFD;
  j[sof + 8] = 0xE8;
  const auto t0 = std::chrono::steady_clock::now();
  const DecodedFrame f = decode_frame(test::jpeg_view(j), DecodeLimits{});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("too large"), std::string::npos) << f.reason;
  EXPECT_LT(ms, 5.0);  // nothing of 4 GB was touched

  DecodeLimits small;
  small.max_width_px = 32;
  EXPECT_FALSE(decode_frame(test::jpeg_view(to_jpeg(test_image(64, 64))), small).ok);
}

TEST(DecodeFrame, DeclaredSizeMustMatchTheHeader) {
  const auto j = to_jpeg(test_image(320, 240));
  EXPECT_TRUE(decode_frame(FrameView{j, Encoding::kJpeg, 320, 240}, DecodeLimits{}).ok);
  EXPECT_FALSE(decode_frame(FrameView{j, Encoding::kJpeg, 640, 480}, DecodeLimits{}).ok);
}

TEST(DecodeFrame, ProgressiveIsRefusedUnlessAllowed) {
  std::vector<std::uint8_t> j;
  cv::imencode(".jpg", test_image(), j, {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
  const auto info = peek_jpeg(j);
  ASSERT_TRUE(info.has_value());
  EXPECT_TRUE(info->progressive);
  EXPECT_FALSE(decode_frame(test::jpeg_view(j), DecodeLimits{}).ok);
  DecodeLimits lim;
  lim.allow_progressive = true;
  EXPECT_TRUE(decode_frame(test::jpeg_view(j), lim).ok);
}

TEST(DecodeFrame, MaxBytesIsAHardLimit) {
  const auto j = to_jpeg(test_image());
  DecodeLimits lim;
  lim.max_bytes = j.size() - 1;
  const DecodedFrame f = decode_frame(test::jpeg_view(j), lim);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("max_bytes"), std::string::npos);
}

TEST(DecodeFrame, RawFramesNeedExactSizes) {
  const cv::Mat img = test_image(100, 50);
  std::vector<std::uint8_t> bytes(img.data, img.data + img.total() * 3);
  EXPECT_TRUE(decode_frame(FrameView{bytes, Encoding::kBgr8, 100, 50}, DecodeLimits{}).ok);
  EXPECT_FALSE(decode_frame(FrameView{bytes, Encoding::kBgr8, 100, 51}, DecodeLimits{}).ok);
  EXPECT_FALSE(decode_frame(FrameView{bytes, Encoding::kBgr8, -100, -50}, DecodeLimits{}).ok);
  EXPECT_FALSE(decode_frame(FrameView{bytes, Encoding::kBgr8, 0, 0}, DecodeLimits{}).ok);
  const DecodedFrame g = decode_frame(FrameView{bytes, Encoding::kGray8, 300, 50}, DecodeLimits{});
  ASSERT_TRUE(g.ok) << g.reason;
  EXPECT_EQ(g.gray.cols, 300);
  bytes.pop_back();
  EXPECT_FALSE(decode_frame(FrameView{bytes, Encoding::kGray8, 300, 50}, DecodeLimits{}).ok);
  EXPECT_FALSE(decode_frame(FrameView{bytes, static_cast<Encoding>(7), 300, 50}, DecodeLimits{}).ok);
}

// Bit flips all over a valid JPEG: the decoder either decodes or refuses, and the
// pipeline answers every one with an observation, never a crash.
TEST(DecodeFrame, CorruptedJpegsNeverCrashThePipeline) {
  const auto j = to_jpeg(test_image());
  VisionPipeline pipe(VisionConfig{});
  const geometry::CameraModel cam = test::default_camera();
  cv::RNG rng(7);
  int bad = 0;
  for (int k = 0; k < 60; ++k) {
    auto c = j;
    const int flips = 1 + k % 8;
    for (int f = 0; f < flips; ++f) {
      // Half of the flips hit the header, where the parser has to cope.
      const std::size_t limit = (k % 2 == 0) ? std::min<std::size_t>(c.size(), 700) : c.size();
      c[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(limit)))] ^=
          static_cast<std::uint8_t>(1u << rng.uniform(0, 8));
    }
    const Observation o = pipe.process(test::jpeg_view(c), cam, test::kH, {}, k * 33'000'000LL);
    if (o.status == ObservationStatus::kBadFrame) {
      ++bad;
      EXPECT_FALSE(o.reason.empty());
    }
    EXPECT_EQ(o.valid, o.status == ObservationStatus::kOk);
  }
  EXPECT_GT(bad, 0);
}

TEST(Pipeline, BadFrameStatusesCarryReasons) {
  VisionPipeline pipe(VisionConfig{});
  const geometry::CameraModel cam = test::default_camera();
  const Observation empty = pipe.process(FrameView{}, cam, test::kH, {}, 0);
  EXPECT_FALSE(empty.valid);
  EXPECT_EQ(empty.status, ObservationStatus::kBadFrame);
  EXPECT_EQ(to_string(empty.status), "BAD_FRAME");

  // A frame of another size than the camera model describes cannot be measured.
  const auto j = to_jpeg(test_image(320, 240));
  const Observation wrong = pipe.process(test::jpeg_view(j), cam, test::kH, {}, 1);
  EXPECT_EQ(wrong.status, ObservationStatus::kBadFrame);
  EXPECT_NE(wrong.reason.find("camera model"), std::string::npos);
}

}  // namespace
}  // namespace cohelm::vision
