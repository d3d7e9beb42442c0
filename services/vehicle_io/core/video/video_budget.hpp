// Video that fits the link: chooses the camera stream's frame rate and JPEG quality so that
// what the receiver gets stays usable on a narrow or lossy tether, from a configured budget
// and the receiver's reports of what arrived (camera/feedback).
//
// The budget B (kbit/s) starts at start_kbit_s (the full stream by default; lower on a narrow
// tether, where flooding the link at once can starve discovery across it). Receiver reports are matched to
// the frames this sender published (by seq); the delivered fraction d is judged over at least
// 20 frames (one lost frame in a short window is not a full link), or at once when more than
// half of at least 4 were lost; the first report, and the first after a silence longer than
// feedback_timeout_s (a cut link, a restarted receiver), only set a baseline: the frames they
// cover predate discovery or went into a dead link, which says nothing of its capacity; after a
// silence the reports of the next resync_s also only move the baseline (a link that comes back
// first delivers what queued on its far side: the reports written during the cut, reliable
// backlogs, discovery). d <
// loss_threshold_frac: the link could not carry the stream's rate R (the current level's estimate), so B =
// min(B, R) * decrease_factor (squared when under half the frames arrive), at most once a second (the frames
// already queued still report loss), and for probe_interval_s growth stops at 95 % of R (the stream probes
// for more now and then, not on every cycle of growth). d at or above recover_threshold_frac: B grows by
// increase_kbit_s_per_s. No report (receiver gone, link cut): B holds. B stays in [min_kbit_s, max_kbit_s].
// Goodput is not used: one lost IP fragment loses a whole frame, so under loss far less arrives than the link
// carries.
//
// A level ladder (frame rate, quality) ordered from best to cheapest is walked: the best
// level whose estimated bit rate fits B is used. A level's frame size estimate is the
// running mean of the frames sent at it, or, before any, the current level's mean scaled by
// a prior of how JPEG size varies with quality.
//
// Pure and deterministic: time is an argument. Not thread-safe (one owner).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace cohelm::vehicle_io::video {

struct Level {
  double fps{30.0};  ///< frames per second published, Hz
  int quality{85};   ///< JPEG quality, 1..100
  int reduce{1};     ///< image size divided by this (1 full, 2 half width and height), 1..4
};

struct BudgetParams {
  bool adaptive{true};          ///< false: always the first level
  double max_kbit_s{20000.0};   ///< budget ceiling (the link's share for video), kbit/s
  double min_kbit_s{150.0};     ///< budget floor, kbit/s
  double start_kbit_s{1500.0};  ///< budget at start (a slow start: a stream that floods a narrow link
                                ///< at once can starve discovery across it), kbit/s
  double loss_threshold_frac{
      0.80};  ///< delivered fraction below this: back off, 1 (random loss of a few % is no congestion)
  double recover_threshold_frac{0.95};  ///< delivered fraction at or above this: grow, 1
  double decrease_factor{0.7};          ///< multiplicative back-off, 1
  double increase_kbit_s_per_s{300.0};  ///< additive growth while delivery is clean, kbit/s per s
  double feedback_timeout_s{2.0};       ///< no report for this long: hold, s
  double resync_s{1.0};  ///< after a silence, reports this long after the first one are no verdict, s
  double probe_interval_s{20.0};    ///< after a back-off, growth stays below the failed rate this long, s
  double size_mean_weight{0.2};     ///< weight of a new frame in a level's mean size, 1
  double initial_frame_bytes{0.0};  ///< guess of a quality-85 frame before any is sent (0: none), bytes
  std::vector<Level> ladder{};      ///< best first; empty: default_ladder(30)
};

/// Frame rate steps down to 15 Hz first, then quality to 55, then rate to 10 Hz and quality to
/// 30; below that the image is halved (a quarter of the pixels: vision finds the tape at 320x240
/// too) at 15 Hz then 10 Hz, quality 55 then 30, and the rate steps to 5 Hz (vision needs about 10 valid
/// observations a second, and more of them at half size serve it better than fewer full ones).
std::vector<Level> default_ladder(double max_fps);

/// Throws std::invalid_argument naming the field for a parameter out of range.
void validate(const BudgetParams& p);

/// What the receiver reports over its window.
struct Feedback {
  uint32_t first_seq{0};  ///< lowest seq received in the window
  uint32_t last_seq{0};   ///< highest seq received in the window
  uint32_t frames_received{0};
  uint64_t bytes_received{0};
  double window_s{0.0};  ///< length of the window, s
};

class VideoBudget {
 public:
  explicit VideoBudget(BudgetParams p);

  /// The level to use for the next frame (index into ladder()).
  std::size_t level() const { return level_; }
  const Level& current() const { return p_.ladder[level_]; }
  const std::vector<Level>& ladder() const { return p_.ladder; }
  double budget_kbit_s() const { return budget_kbit_s_; }
  /// Delivered fraction of the last report, 1 before any.
  double delivered_frac() const { return delivered_; }

  /// A frame was published at level `lvl` with this seq and size. t_s: sender time, s.
  void on_sent(double t_s, uint32_t seq, std::size_t bytes, std::size_t lvl);
  /// A receiver report arrived at sender time t_s. Returns true when the level changed.
  bool on_feedback(double t_s, const Feedback& fb);
  /// Re-picks the level after size estimates changed (no report: the budget holds).
  /// Returns true when the level changed.
  bool tick(double t_s);

  /// Estimated bit rate of a level, kbit/s (0 when nothing is known yet).
  double estimate_kbit_s(std::size_t lvl) const;

 private:
  bool pick(double t_s);

  BudgetParams p_;
  double budget_kbit_s_;
  std::size_t level_{0};
  double delivered_{1.0};
  double last_feedback_s_{-1.0};
  double hold_until_s_{-1.0};     // no second back-off before this
  double resync_until_s_{-1.0};   // after a silence, no verdict before this
  double ceiling_kbit_s_{0.0};    // growth stops here ...
  double ceiling_until_s_{-1.0};  // ... until this time
  uint32_t last_seq_{0};          // last_seq of the previous report
  uint32_t acc_published_{0};     // frames covered since the last verdict
  uint32_t acc_received_{0};
  double last_down_s_{-1e9};  // last step down
  bool have_last_seq_{false};
  std::vector<double> mean_bytes_;  // per level; 0 = none sent yet
  struct Sent {
    uint32_t seq;
    double t_s;
  };
  std::deque<Sent> sent_;  // recent published frames, for matching reports
};

}  // namespace cohelm::vehicle_io::video
