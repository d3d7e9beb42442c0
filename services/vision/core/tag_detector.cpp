#include "services/vision/core/tag_detector.hpp"

#include <algorithm>
#include <exception>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

namespace cohelm::vision {

struct TagDetector::Impl {
  apriltag_family_t* family{nullptr};
  apriltag_detector_t* detector{nullptr};

  ~Impl() {
    if (detector != nullptr) apriltag_detector_destroy(detector);
    if (family != nullptr) tag36h11_destroy(family);
  }
};

TagDetector::TagDetector(const TagParams& params) : impl_(std::make_unique<Impl>()), params_(params) {
  impl_->family = tag36h11_create();
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family, std::clamp(params.max_hamming, 0, 2));
  impl_->detector->quad_decimate = static_cast<float>(params.quad_decimate);
  impl_->detector->quad_sigma = static_cast<float>(params.quad_sigma);
  impl_->detector->nthreads = 1;
  impl_->detector->refine_edges = params.refine_edges;
  impl_->detector->qtp.min_white_black_diff = params.min_white_black_diff;
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

std::vector<TagDetection> TagDetector::detect(const cv::Mat& gray, int reduced_by) {
  std::vector<TagDetection> out;
  if (!impl_ || gray.empty() || gray.type() != CV_8UC1) return out;
  impl_->detector->quad_decimate =
      static_cast<float>(std::max(1.0, params_.quad_decimate / static_cast<double>(std::max(1, reduced_by))));
  // libapriltag only reads the image; it needs a stride, which a cv::Mat provides.
  image_u8_t im{gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.data};
  zarray_t* dets = apriltag_detector_detect(impl_->detector, &im);
  if (dets == nullptr) return out;
  try {
    for (int i = 0; i < zarray_size(dets); ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(dets, i, &d);
      if (d == nullptr || d->hamming > params_.max_hamming ||
          static_cast<double>(d->decision_margin) < params_.min_decision_margin) {
        continue;
      }
      TagDetection t;
      t.id = d->id;
      t.hamming = d->hamming;
      t.decision_margin = static_cast<double>(d->decision_margin);
      t.center = {d->c[0], d->c[1]};
      for (std::size_t k = 0; k < 4; ++k) t.corners[k] = {d->p[k][0], d->p[k][1]};
      out.push_back(t);
    }
  } catch (const std::exception&) {
    out.clear();  // only allocation can throw here; an empty answer is the safe one
  }
  apriltag_detections_destroy(dets);
  std::sort(out.begin(), out.end(), [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  return out;
}

}  // namespace cohelm::vision
