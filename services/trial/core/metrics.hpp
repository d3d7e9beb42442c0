// The paper's trial metrics (section III-D), accumulated from samples as they come, the
// same way for a live trial over DDS and for a lockstep trial. Pure; a value type.
//
// - RMSE of e2 and e3 from the ground truth, over the truth samples from the start to the
//   goal (uniformly sampled; the caller feeds a fixed rate), and from vision's VALID
//   observations beside it (what the system believed).
// - vision's error against the truth: per valid frame outside a gap, vision's e2/e3 minus
//   the true e2/e3 at the pose that frame was taken from (lockstep only: there the pose of
//   each frame is known exactly); RMS and largest magnitude.
// - task time: start to goal (or to the time limit when not completed).
// - assist-active fraction: share of control status samples with the assistance acting.
// - path-lost episodes: stretches of at least min_episode_s in which vision reports no
//   valid path although the tape is under the reference point (not in a gap), after it
//   first saw the path: the vehicle has left the tape.
// - largest |e2|, and the targets the (simulated) operator recognised.
#pragma once

#include <cstdint>
#include <optional>

namespace cohelm::trial {

struct MetricsParams {
  double min_episode_s{0.3};  ///< shortest path-lost episode counted, default 0.3, [0, 10], s
};

struct TrialMetrics {
  bool completed{false};
  double time_s{0.0};
  double rmse_e2_m{0.0};
  double rmse_e3_rad{0.0};
  std::optional<double> rmse_e2_vision_m;  ///< empty without valid observations
  std::optional<double> rmse_e3_vision_rad;
  std::optional<double> vision_error_rms_e2_m;  ///< empty without add_vision_error samples
  std::optional<double> vision_error_rms_e3_rad;
  std::optional<double> vision_error_max_e2_m;  ///< largest |vision e2 - true e2|
  std::optional<double> vision_error_max_e3_rad;
  double max_abs_e2_m{0.0};
  double assist_active_fraction{0.0};
  int path_lost_episodes{0};
  double path_lost_s{0.0};
  std::uint64_t truth_samples{0};
  /// Truth samples without a reference (the vehicle too far from the path): not in any
  /// RMSE; their share of all truth samples.
  std::uint64_t no_reference_samples{0};
  double no_reference_fraction{0.0};
  std::uint64_t vision_samples{0};
  std::uint64_t vision_valid{0};
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const MetricsParams& p = {}) : p_(p) {}
  /// The trial starts at t_s (samples before it are ignored).
  void start(double t_s);
  void add_truth(double t_s, double e2_m, double e3_rad, bool in_gap);
  /// A truth sample without a reference: counted, in no RMSE.
  void add_no_reference(double t_s);
  void add_vision(double t_s, bool valid, double e2_m, double e3_rad);
  /// Vision's error against the truth at the frame's pose (vision minus truth), for a
  /// valid observation outside a gap.
  void add_vision_error(double t_s, double de2_m, double de3_rad);
  void add_status(double t_s, bool assist_active);
  /// Ends the trial at t_s; completed when the goal was reached.
  void finish(double t_s, bool completed);
  TrialMetrics result() const;
  bool started() const { return start_s_.has_value(); }

 private:
  void close_episode(double t_s);

  MetricsParams p_;
  std::optional<double> start_s_;
  std::optional<double> end_s_;
  bool completed_{false};
  double sum_e2_{0.0}, sum_e3_{0.0};
  std::uint64_t n_truth_{0};
  std::uint64_t n_noref_{0};
  double sum_ve2_{0.0}, sum_ve3_{0.0};
  std::uint64_t n_vis_{0}, n_vis_valid_{0};
  double sum_de2_{0.0}, sum_de3_{0.0}, max_de2_{0.0}, max_de3_{0.0};
  std::uint64_t n_verr_{0};
  double max_e2_{0.0};
  std::uint64_t n_status_{0}, n_active_{0};
  bool in_gap_{false};
  bool acquired_{false};
  std::optional<double> lost_since_;
  int episodes_{0};
  double lost_s_{0.0};
};

}  // namespace cohelm::trial
