#include "services/trial/core/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::trial {

void MetricsAccumulator::start(double t_s) {
  *this = MetricsAccumulator(p_);
  start_s_ = t_s;
}

void MetricsAccumulator::add_truth(double t_s, double e2_m, double e3_rad, bool in_gap) {
  if (!start_s_ || end_s_ || t_s < *start_s_) return;
  sum_e2_ += e2_m * e2_m;
  sum_e3_ += e3_rad * e3_rad;
  ++n_truth_;
  max_e2_ = std::max(max_e2_, std::abs(e2_m));
  in_gap_ = in_gap;
  // Entering a gap ends a lost episode: not seeing the tape there is expected.
  if (in_gap_) close_episode(t_s);
}

void MetricsAccumulator::add_no_reference(double t_s) {
  if (!start_s_ || end_s_ || t_s < *start_s_) return;
  ++n_noref_;
}

void MetricsAccumulator::add_vision(double t_s, bool valid, double e2_m, double e3_rad) {
  if (!start_s_ || end_s_ || t_s < *start_s_) return;
  ++n_vis_;
  if (valid) {
    ++n_vis_valid_;
    sum_ve2_ += e2_m * e2_m;
    sum_ve3_ += e3_rad * e3_rad;
    close_episode(t_s);
    acquired_ = true;
  } else if (acquired_ && !in_gap_ && !lost_since_) {
    // Only after the path was first seen: a start on the end of the tape is not "lost".
    lost_since_ = t_s;
  }
}

void MetricsAccumulator::add_vision_error(double t_s, double de2_m, double de3_rad) {
  if (!start_s_ || end_s_ || t_s < *start_s_) return;
  sum_de2_ += de2_m * de2_m;
  sum_de3_ += de3_rad * de3_rad;
  max_de2_ = std::max(max_de2_, std::abs(de2_m));
  max_de3_ = std::max(max_de3_, std::abs(de3_rad));
  ++n_verr_;
}

void MetricsAccumulator::close_episode(double t_s) {
  if (!lost_since_) return;
  const double d = t_s - *lost_since_;
  if (d >= p_.min_episode_s) {
    ++episodes_;
    lost_s_ += d;
  }
  lost_since_.reset();
}

void MetricsAccumulator::add_status(double t_s, bool assist_active) {
  if (!start_s_ || end_s_ || t_s < *start_s_) return;
  ++n_status_;
  if (assist_active) ++n_active_;
}

void MetricsAccumulator::finish(double t_s, bool completed) {
  if (!start_s_ || end_s_) return;
  close_episode(t_s);
  end_s_ = t_s;
  completed_ = completed;
}

TrialMetrics MetricsAccumulator::result() const {
  TrialMetrics m;
  m.completed = completed_;
  if (start_s_) m.time_s = (end_s_ ? *end_s_ : *start_s_) - *start_s_;
  if (n_truth_ > 0) {
    m.rmse_e2_m = std::sqrt(sum_e2_ / static_cast<double>(n_truth_));
    m.rmse_e3_rad = std::sqrt(sum_e3_ / static_cast<double>(n_truth_));
  }
  if (n_vis_valid_ > 0) {
    m.rmse_e2_vision_m = std::sqrt(sum_ve2_ / static_cast<double>(n_vis_valid_));
    m.rmse_e3_vision_rad = std::sqrt(sum_ve3_ / static_cast<double>(n_vis_valid_));
  }
  if (n_verr_ > 0) {
    m.vision_error_rms_e2_m = std::sqrt(sum_de2_ / static_cast<double>(n_verr_));
    m.vision_error_rms_e3_rad = std::sqrt(sum_de3_ / static_cast<double>(n_verr_));
    m.vision_error_max_e2_m = max_de2_;
    m.vision_error_max_e3_rad = max_de3_;
  }
  m.max_abs_e2_m = max_e2_;
  m.assist_active_fraction =
      n_status_ > 0 ? static_cast<double>(n_active_) / static_cast<double>(n_status_) : 0.0;
  m.path_lost_episodes = episodes_;
  m.path_lost_s = lost_s_;
  m.truth_samples = n_truth_;
  m.no_reference_samples = n_noref_;
  if (n_truth_ + n_noref_ > 0)
    m.no_reference_fraction = static_cast<double>(n_noref_) / static_cast<double>(n_truth_ + n_noref_);
  m.vision_samples = n_vis_;
  m.vision_valid = n_vis_valid_;
  return m;
}

}  // namespace cohelm::trial
