// libFuzzer entry: arbitrary bytes through VisionPipeline::process(). The first byte picks
// the encoding and a camera distance; the rest is the frame. A JPEG gets a camera model of
// the size its header declares (so decoding and the tape/tag stages are reached); raw
// frames get a 64 px wide camera. The pipeline is reset per input: runs are reproducible.
// Built by run_fuzz.sh with clang (-fsanitize=fuzzer,address) and, with g++, by the
// fuzz_vision_replay test, which feeds it the corpus.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "services/vision/core/vision_pipeline.hpp"

namespace {

cohelm::vision::VisionPipeline& pipeline() {
  static const std::unique_ptr<cohelm::vision::VisionPipeline> p = [] {
    cohelm::vision::VisionConfig cfg;
    cfg.limits.max_width_px = 1280;  // keeps each input fast; the limit logic is the same
    cfg.limits.max_height_px = 1280;
    return std::make_unique<cohelm::vision::VisionPipeline>(cfg);
  }();
  return *p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cohelm;
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  const std::span<const std::uint8_t> body(data + 1, size - 1);
  vision::FrameView frame{body, static_cast<vision::Encoding>(mode % 3), 0, 0};
  int w = 640;
  int h = 480;
  if (frame.encoding == vision::Encoding::kJpeg) {
    if (const auto info = vision::peek_jpeg(body)) {
      w = info->width_px;
      h = info->height_px;
    }
  } else {
    const std::size_t ch = frame.encoding == vision::Encoding::kBgr8 ? 3 : 1;
    w = 64;
    h = static_cast<int>(body.size() / (64 * ch));
    frame.width_px = w;
    frame.height_px = h;
  }
  // Mostly the real distance; sometimes an unusable one.
  const double distances[4] = {0.7, 0.45, std::nan(""), -1.0};
  const double h_m = distances[(mode >> 2) % 4];
  const geometry::CameraModel cam =
      geometry::CameraModel::from_fov(w, h, 1.4, {0.05 * ((mode >> 4) % 3), 0.0});
  vision::TagTable tags;
  tags.tags = {{0, -1.43}, {1, 0.0}, {2, -1.43}, {3, 0.0}};
  vision::VisionPipeline& p = pipeline();
  p.reset();
  const vision::Observation o = p.process(frame, cam, h_m, tags, 0);
  // Invariants every answer must keep.
  if (o.valid != (o.status == vision::ObservationStatus::kOk)) __builtin_trap();
  if (o.valid && (!std::isfinite(o.e2_m) || !std::isfinite(o.e3_rad) || !std::isfinite(o.rho_1_m) ||
                  o.confidence < 0.0 || o.confidence > 1.0)) {
    __builtin_trap();
  }
  if (!o.valid && o.reason.empty()) __builtin_trap();
  return 0;
}
