// Vision pipeline cost per frame, beside a bare JPEG decode and the raw libapriltag
// detector on the same frames in the same run, at 640x480 and 1280x720. Frames: the
// simulator's renderer along the u_path (JPEG q85, as vehicle_io sends them). Prints
// median and p99 per stage and the ratios; one thread (the pipeline's design point). Then
// each stage of process() as the core runs it, issue 13's target (process() within 1.5x of a
// bare cv::imdecode, both timed back to back frame by frame, so load slows both alike), and
// a digest of the observations of one pass (equal digests = the same outputs, bit for bit).
//   bench_vision [frames=120] [repeats=3]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"
#include "services/vision/core/colour_mask.hpp"
#include "services/vision/core/vision_pipeline.hpp"

namespace {

using namespace cohelm;
using Clock = std::chrono::steady_clock;

struct Figures {
  double median_ms;
  double p99_ms;
};

Figures time_all(const std::vector<std::vector<std::uint8_t>>& frames, int repeats,
                 const std::function<void(std::size_t)>& f) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const auto t0 = Clock::now();
      f(i);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2],
          ms[std::min(ms.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(ms.size())))]};
}

// The library as shipped (its defaults but quad_decimate 2, one thread), for comparison
// with the tuned detector inside the pipeline.
struct RawApriltag {
  apriltag_family_t* fam = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  RawApriltag() {
    apriltag_detector_add_family_bits(td, fam, 1);
    td->quad_decimate = 2.0f;
    td->nthreads = 1;
  }
  ~RawApriltag() {
    apriltag_detector_destroy(td);
    tag36h11_destroy(fam);
  }
  RawApriltag(const RawApriltag&) = delete;
  RawApriltag& operator=(const RawApriltag&) = delete;
  int detect(const cv::Mat& gray) {
    image_u8_t im{gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.data};
    zarray_t* d = apriltag_detector_detect(td, &im);
    const int n = zarray_size(d);
    apriltag_detections_destroy(d);
    return n;
  }
};

void run(const scenario::Scenario& sc, int w, int h, int n_frames, int repeats) {
  const geometry::CameraModel cam = geometry::CameraModel::from_fov(w, h, 80.0 * geometry::kPi / 180.0);
  const vehicle_io::SurfaceRenderer renderer(sc, cam, vehicle_io::RenderOptions{});
  std::vector<std::vector<std::uint8_t>> jpgs;
  std::vector<cv::Mat> grays;
  cv::Mat img;
  for (int i = 0; i < n_frames; ++i) {
    // Spread over the whole path (tags, arcs and gaps included), with some heading error.
    const double s = (i + 0.5) * sc.path.length() / n_frames;
    geometry::Pose2 q = sc.path.pose_at(s);
    q.theta += 0.3 * std::sin(1.7 * s);
    renderer.render(q, 0.7, static_cast<std::uint64_t>(i), img);
    jpgs.emplace_back();
    vehicle_io::encode_jpeg(img, 85, jpgs.back());
    cv::Mat g;
    cv::cvtColor(cv::imdecode(jpgs.back(), cv::IMREAD_COLOR), g, cv::COLOR_BGR2GRAY);
    grays.push_back(g);
  }
  vision::VisionConfig cfg;
  cfg.tape.colour = vision::TapeColour::from_bgr(sc.colours.tape.b, sc.colours.tape.g, sc.colours.tape.r);
  cfg.tape.tape_width_m = sc.tape_width_m;
  vision::TagTable table;
  for (const scenario::Tag& t : sc.tags) table.tags.push_back({t.id, t.curvature_after_1_m});
  const auto view = [&](std::size_t i) { return vision::FrameView{jpgs[i], vision::Encoding::kJpeg, w, h}; };

  std::size_t sink = 0;
  const Figures decode = time_all(jpgs, repeats, [&](std::size_t i) {
    sink += static_cast<std::size_t>(cv::imdecode(jpgs[i], cv::IMREAD_COLOR).cols);
  });
  RawApriltag raw;
  std::size_t n_raw = 0;
  std::size_t n_tuned = 0;
  const Figures raw_tags = time_all(
      jpgs, repeats, [&](std::size_t i) { n_raw += static_cast<std::size_t>(raw.detect(grays[i])); });
  vision::TagDetector tuned(cfg.tags);
  const Figures tuned_tags =
      time_all(jpgs, repeats, [&](std::size_t i) { n_tuned += tuned.detect(grays[i]).size(); });
  std::vector<cv::Mat> bgrs;
  for (const auto& j : jpgs) bgrs.push_back(cv::imdecode(j, cv::IMREAD_COLOR));
  vision::TapeDetector tape(cfg.tape);
  int tape_ok = 0;
  const Figures tape_fig = time_all(jpgs, repeats, [&](std::size_t i) {
    tape_ok += tape.detect(bgrs[i], cam, 0.7, {}).status == vision::ObservationStatus::kOk ? 1 : 0;
  });
  // A digest of one pass with the default tag cadence (FNV-1a over status, e2, e3, rho,
  // confidence, rho_fit, width, rms, tags): equal digests before and after a change mean the
  // same observations, bit for bit.
  std::uint64_t digest = 14695981039346656037ull;
  const auto mix = [&](const void* p, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k)
      digest = (digest ^ static_cast<const std::uint8_t*>(p)[k]) * 1099511628211ull;
  };
  {
    vision::VisionPipeline once(cfg);
    std::int64_t t = 0;
    for (std::size_t i = 0; i < jpgs.size(); ++i) {
      const vision::Observation o = once.process(view(i), cam, 0.7, table, t += 33'000'000);
      const double v[] = {o.e2_m,        o.e3_rad,       o.rho_1_m,  o.confidence,
                          o.rho_fit_1_m, o.tape_width_m, o.fit_rms_m};
      mix(v, sizeof v);
      mix(&o.status, sizeof o.status);
      for (int id : o.tag_ids) mix(&id, sizeof id);
    }
  }
  cfg.tag_every_n_frames = 1;
  vision::VisionPipeline every(cfg);
  std::int64_t t_ns = 0;
  const Figures full = time_all(jpgs, repeats, [&](std::size_t i) {
    sink += every.process(view(i), cam, 0.7, table, t_ns += 33'000'000).tag_ids.size();
  });
  cfg.tag_every_n_frames = 3;
  vision::VisionPipeline third(cfg);
  const Figures full3 = time_all(jpgs, repeats, [&](std::size_t i) {
    sink += third.process(view(i), cam, 0.7, table, t_ns += 33'000'000).tag_ids.size();
  });

  // The stages of process() one by one, each as the core does it (the same parameters), on
  // the same frames: where the time goes.
  cv::Mat hsv, mask, mask2, opened, gray_out, dec;
  const vision::TapeColour& col = cfg.tape.colour;
  const double lo_h = std::fmod(col.hue_center_deg - col.hue_halfwidth_deg + 360.0, 360.0) * 256.0 / 360.0;
  const double hi_h = std::fmod(col.hue_center_deg + col.hue_halfwidth_deg + 360.0, 360.0) * 256.0 / 360.0;
  const Figures st_decode_reuse = time_all(jpgs, repeats, [&](std::size_t i) {
    cv::imdecode(jpgs[i], cv::IMREAD_COLOR, &dec);
    sink += static_cast<std::size_t>(dec.cols);
  });
  const Figures st_decode_core = time_all(jpgs, repeats, [&](std::size_t i) {
    sink += static_cast<std::size_t>(vision::decode_frame(view(i), cfg.limits).bgr.cols);
  });
  cv::Mat dec_half;
  const Figures st_decode_half = time_all(jpgs, repeats, [&](std::size_t i) {
    cv::imdecode(jpgs[i], cv::IMREAD_REDUCED_COLOR_2, &dec_half);
    sink += static_cast<std::size_t>(dec_half.cols);
  });
  std::vector<cv::Mat> halves;
  for (const auto& j : jpgs) halves.push_back(cv::imdecode(j, cv::IMREAD_REDUCED_COLOR_2));
  const geometry::CameraModel cam_half = [&] {
    geometry::CameraModel c = geometry::reduced(cam, 2);
    c.width_px = halves.front().cols;
    c.height_px = halves.front().rows;
    return c;
  }();
  vision::TapeDetector tape_half(cfg.tape);
  int tape_half_ok = 0;
  const Figures st_tape_half = time_all(jpgs, repeats, [&](std::size_t i) {
    tape_half_ok +=
        tape_half.detect(halves[i], cam_half, 0.7, {}).status == vision::ObservationStatus::kOk ? 1 : 0;
  });
  // The tags as the core runs them on 640x480 frames: on the half-size image, with the quad
  // search of the full size (detect(gray, 2): quad_decimate 1 there).
  std::vector<cv::Mat> half_grays;
  for (const cv::Mat& hb : halves) {
    cv::Mat g;
    cv::cvtColor(hb, g, cv::COLOR_BGR2GRAY);
    half_grays.push_back(g);
  }
  std::size_t n_half_tags = 0;
  const Figures st_tags_half =
      time_all(jpgs, repeats, [&](std::size_t i) { n_half_tags += tuned.detect(half_grays[i], 2).size(); });
  const Figures st_decode_gray = time_all(jpgs, repeats, [&](std::size_t i) {
    sink += static_cast<std::size_t>(cv::imdecode(jpgs[i], cv::IMREAD_GRAYSCALE).cols);
  });
  const auto tb0 = Clock::now();
  const vision::ColourMask table_once(cfg.tape.colour);
  const double table_ms = std::chrono::duration<double, std::milli>(Clock::now() - tb0).count();
  const Figures st_table = time_all(jpgs, repeats, [&](std::size_t i) { table_once.apply(bgrs[i], mask); });
  const Figures st_hsv =
      time_all(jpgs, repeats, [&](std::size_t i) { cv::cvtColor(bgrs[i], hsv, cv::COLOR_BGR2HSV_FULL); });
  const Figures st_range = time_all(jpgs, repeats, [&](std::size_t i) {
    cv::cvtColor(bgrs[i], hsv, cv::COLOR_BGR2HSV_FULL);
    if (lo_h <= hi_h) {
      cv::inRange(hsv, cv::Scalar(std::ceil(lo_h), col.sat_min, col.val_min),
                  cv::Scalar(std::floor(hi_h), 255, 255), mask);
    } else {
      cv::inRange(hsv, cv::Scalar(std::ceil(lo_h), col.sat_min, col.val_min), cv::Scalar(255, 255, 255),
                  mask);
      cv::inRange(hsv, cv::Scalar(0, col.sat_min, col.val_min), cv::Scalar(std::floor(hi_h), 255, 255),
                  mask2);
      cv::bitwise_or(mask, mask2, mask);
    }
  });
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(cfg.tape.open_px, cfg.tape.open_px));
  const Figures st_open =
      time_all(jpgs, repeats, [&](std::size_t) { cv::morphologyEx(mask, opened, cv::MORPH_OPEN, kernel); });
  std::vector<std::vector<cv::Point>> contours;
  const Figures st_contours = time_all(jpgs, repeats, [&](std::size_t) {
    cv::Mat m = opened.clone();
    cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  });
  const Figures st_gray =
      time_all(jpgs, repeats, [&](std::size_t i) { cv::cvtColor(bgrs[i], gray_out, cv::COLOR_BGR2GRAY); });

  // The target (issue 13): process() within 1.5x of a bare decode of the same frame. Timed
  // frame by frame, decode then process() back to back, so a loaded machine slows both alike.
  vision::VisionPipeline paired(cfg);
  std::vector<double> dec_ms, proc_ms, proc_tag_ms, proc_between_ms;
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t i = 0; i < jpgs.size(); ++i) {
      const auto t0 = Clock::now();
      sink += static_cast<std::size_t>(cv::imdecode(jpgs[i], cv::IMREAD_COLOR).cols);
      const auto t1 = Clock::now();
      const vision::Observation o = paired.process(view(i), cam, 0.7, table, t_ns += 33'000'000);
      const auto t2 = Clock::now();
      sink += o.tag_ids.size();
      dec_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      proc_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      (o.tags_run ? proc_tag_ms : proc_between_ms).push_back(proc_ms.back());
    }
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  // The mean of the fastest 90 %: the cost per frame without the preemptions of a loaded machine.
  const auto mean = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    v.resize(std::max<std::size_t>(1, v.size() * 9 / 10));
    double a = 0.0;
    for (double x : v) a += x;
    return a / static_cast<double>(v.size());
  };

  std::printf(
      "\n%dx%d, %d frames x %d repeats (JPEG q85, mean %zu bytes); tape found in %d of %d runs\n", w, h,
      n_frames, repeats,
      [&] {
        std::size_t b = 0;
        for (const auto& j : jpgs) b += j.size();
        return b / jpgs.size();
      }(),
      tape_ok, n_frames * repeats);
  std::printf("  tape found on the half-size image in %d of %d runs\n", tape_half_ok, n_frames * repeats);
  std::printf("  %-44s %8s %8s %8s\n", "stage", "median", "p99", "x decode");
  const auto row = [&](const char* name, Figures f) {
    std::printf("  %-44s %6.3f ms %6.3f ms %6.2f\n", name, f.median_ms, f.p99_ms,
                f.median_ms / decode.median_ms);
  };
  row("bare JPEG decode (cv::imdecode, colour)", decode);
  row("raw libapriltag (defaults, decimate 2)", raw_tags);
  row("tuned TagDetector (decimate 2, wb diff 20)", tuned_tags);
  row("tape detector on the full-size image", tape_fig);
  std::printf("  stages of process(), each as the core runs it:\n");
  row("  decode into a reused image (imdecode dst)", st_decode_reuse);
  row("  decode_frame() (header checks + imdecode)", st_decode_core);
  row("  decode straight to gray (IMREAD_GRAYSCALE)", st_decode_gray);
  row("  decode at half size (IMREAD_REDUCED_COLOR_2)", st_decode_half);
  row("  tape detector on the half-size image", st_tape_half);
  row("  tags on the half-size gray (full-size grid)", st_tags_half);
  row("  BGR -> HSV_FULL (cvtColor)", st_hsv);
  row("  BGR -> HSV + hue/sat/val window (inRange)", st_range);
  row("  the same mask from the colour table (core)", st_table);
  row("  3x3 opening (morphologyEx)", st_open);
  row("  external contours (findContours, with a copy)", st_contours);
  row("  BGR -> gray for the tags (cvtColor)", st_gray);
  row("process(): decode + tape + tags every frame", full);
  row("process(): decode + tape + tags every 3rd", full3);
  std::printf(
      "  target process() (tags every 3rd) <= 1.5 x decode, paired frame by frame: median %.3f / %.3f ms = "
      "%.2f, "
      "mean of the fastest 90 %% %.3f / %.3f ms = %.2f\n",
      median(proc_ms), median(dec_ms), median(proc_ms) / median(dec_ms), mean(proc_ms), mean(dec_ms),
      mean(proc_ms) / mean(dec_ms));
  std::printf(
      "  process() by frame kind, median: with tags %.3f ms, between tags "
      "%.3f ms\n",
      median(proc_tag_ms), median(proc_between_ms));
  std::printf("  colour table built once per window in %.1f ms\n", table_ms);
  std::printf("  observations digest (%zu frames, tags every 3rd): %016llx\n", jpgs.size(),
              static_cast<unsigned long long>(digest));
  std::printf(
      "  process() / (decode + raw apriltag) = %.2f; tags found: raw %zu, tuned %zu, tuned on the half-size "
      "gray %zu\n",
      full.median_ms / (decode.median_ms + raw_tags.median_ms), n_raw, n_tuned, n_half_tags);
  if (sink == 42) std::printf(" ");  // keeps the work observable
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 120;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const scenario::Scenario sc = scenario::load_scenario(scenario::find_scenario("u_path"));
  run(sc, 640, 480, frames, repeats);
  run(sc, 1280, 720, frames, repeats);
  return 0;
}
