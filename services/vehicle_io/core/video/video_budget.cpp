#include "services/vehicle_io/core/video/video_budget.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace cohelm::vehicle_io::video {

namespace {

// How JPEG size varies with quality, relative: only ratios are used, to guess the size of a
// level not yet sent from one that was (measured on rendered pool frames: q85 -> q50 about
// halves a frame, q50 -> q30 takes another quarter off). Real sizes replace it at once.
double quality_prior(int q) {
  const double x = std::clamp(q, 1, 100) / 100.0;
  return 0.2 + 0.8 * x * x * x;
}

// JPEG size against the image reduction: fewer pixels, but the header and the tape's edges
// stay; a conservative (high) guess until frames at the level have been sent.
double reduce_prior(int reduce) { return 1.0 / std::pow(static_cast<double>(std::max(1, reduce)), 1.5); }

double size_prior(const Level& l) { return quality_prior(l.quality) * reduce_prior(l.reduce); }

// After a back-off the frames already queued still arrive late or not at all; one more
// report of loss within this time says nothing new.
constexpr double kHoldAfterDecreaseS = 1.0;
// Delivery is judged over at least this many published frames (at 10 Hz, 2 s) ...
constexpr uint32_t kFramesForVerdict = 20;
// ... or at once when most of at least this many were lost.
constexpr uint32_t kMinFramesForSevere = 4;
// A report grows the budget only when it covers at least this many frames.
constexpr uint32_t kMinFramesForGrowth = 2;
// After a step down, no step up for this long.
constexpr double kUpgradeDwellS = 2.0;
// Moving to a better level needs this much headroom, so that levels do not flap.
constexpr double kUpgradeHeadroom = 0.9;
// Delivered fraction below this: the back-off is squared.
constexpr double kSevereLossFrac = 0.5;
// Growth stops at this fraction of the rate that last failed (until the probe time).
constexpr double kCeilingFraction = 0.95;
// Published frames are remembered this long to match reports.
constexpr double kSentMemoryS = 10.0;

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string(field) + ": " + why);
}

}  // namespace

std::vector<Level> default_ladder(double max_fps) {
  // Vision needs about 10 valid observations a second: the rate comes down to 15 Hz, then
  // quality (the tape stays clear at q40), then the rate again.
  std::vector<Level> l;
  l.push_back({max_fps, 85});
  for (double f : {20.0, 15.0})
    if (f < max_fps) l.push_back({f, 85});
  const double fifteen = std::min(15.0, max_fps);
  for (int q : {70, 55}) l.push_back({fifteen, q});
  for (double f : {12.0, 10.0})
    if (f < fifteen) l.push_back({f, 55});
  const double ten = std::min(10.0, max_fps);
  for (int q : {40, 30}) l.push_back({ten, q});
  l.push_back({fifteen, 55, 2});
  for (int q : {55, 30}) l.push_back({ten, q, 2});
  for (double f : {8.0, 6.0, 5.0})
    if (f < ten) l.push_back({f, 30, 2});
  return l;
}

void validate(const BudgetParams& p) {
  require(p.min_kbit_s > 0.0 && p.min_kbit_s <= p.max_kbit_s, "min_kbit_s", "must be in (0, max_kbit_s]");
  require(p.start_kbit_s >= p.min_kbit_s && p.start_kbit_s <= p.max_kbit_s, "start_kbit_s",
          "must be in [min_kbit_s, max_kbit_s]");
  require(p.loss_threshold_frac > 0.0 && p.loss_threshold_frac < p.recover_threshold_frac &&
              p.recover_threshold_frac <= 1.0,
          "loss_threshold_frac", "needs 0 < loss < recover <= 1");
  require(p.decrease_factor > 0.0 && p.decrease_factor < 1.0, "decrease_factor", "must be in (0, 1)");
  require(p.increase_kbit_s_per_s >= 0.0, "increase_kbit_s_per_s", "must be >= 0");
  require(p.feedback_timeout_s > 0.0, "feedback_timeout_s", "must be > 0");
  require(p.resync_s >= 0.0 && std::isfinite(p.resync_s), "resync_s", "must be >= 0");
  require(p.probe_interval_s >= 0.0, "probe_interval_s", "must be >= 0");
  require(p.size_mean_weight > 0.0 && p.size_mean_weight <= 1.0, "size_mean_weight", "must be in (0, 1]");
  require(p.initial_frame_bytes >= 0.0, "initial_frame_bytes", "must be >= 0");
  for (const auto& l : p.ladder)
    require(l.fps > 0.0 && l.quality >= 1 && l.quality <= 100 && l.reduce >= 1 && l.reduce <= 4, "ladder",
            "fps > 0, quality in [1, 100] and reduce in [1, 4]");
}

VideoBudget::VideoBudget(BudgetParams p) : p_(std::move(p)), budget_kbit_s_(p_.start_kbit_s) {
  if (p_.ladder.empty()) p_.ladder = default_ladder(30.0);
  validate(p_);
  mean_bytes_.assign(p_.ladder.size(), 0.0);
  pick(0.0);
  last_down_s_ = -1e9;  // the start is no step down
}

double VideoBudget::estimate_kbit_s(std::size_t lvl) const {
  const Level& l = p_.ladder.at(lvl);
  double bytes = mean_bytes_[lvl];
  if (bytes <= 0.0) {
    // Scale from the current level, or from any level that has been sent.
    std::size_t ref = level_;
    if (mean_bytes_[ref] <= 0.0) {
      ref = p_.ladder.size();
      for (std::size_t i = 0; i < mean_bytes_.size(); ++i)
        if (mean_bytes_[i] > 0.0) ref = i;
      if (ref == p_.ladder.size())
        return l.fps * p_.initial_frame_bytes * size_prior(l) / quality_prior(85) * 8.0 / 1000.0;
    }
    bytes = mean_bytes_[ref] * size_prior(l) / size_prior(p_.ladder[ref]);
  }
  return l.fps * bytes * 8.0 / 1000.0;
}

bool VideoBudget::pick(double t_s) {
  if (!p_.adaptive) return false;
  std::size_t best = p_.ladder.size() - 1;
  for (std::size_t i = 0; i < p_.ladder.size(); ++i) {
    const double need = estimate_kbit_s(i) / (i < level_ ? kUpgradeHeadroom : 1.0);
    if (need <= budget_kbit_s_) {
      best = i;
      break;
    }
  }
  if (best < level_) {
    // Up one level at a time, and not right after a step down: frame sizes vary with the
    // scene, and a level on the edge of the budget would otherwise flap frame by frame.
    if (t_s - last_down_s_ < kUpgradeDwellS) return false;
    best = level_ - 1;
  } else if (best > level_) {
    last_down_s_ = t_s;
  }
  const bool changed = best != level_;
  level_ = best;
  return changed;
}

void VideoBudget::on_sent(double t_s, uint32_t seq, std::size_t bytes, std::size_t lvl) {
  if (lvl >= mean_bytes_.size()) return;
  double& m = mean_bytes_[lvl];
  m = m <= 0.0 ? static_cast<double>(bytes) : m + p_.size_mean_weight * (static_cast<double>(bytes) - m);
  sent_.push_back({seq, t_s});
  while (!sent_.empty() && sent_.front().t_s < t_s - kSentMemoryS) sent_.pop_front();
}

bool VideoBudget::on_feedback(double t_s, const Feedback& fb) {
  // Frames this sender published that the report covers: those up to last_seq not covered
  // by the previous report; with nothing received, those published during the window.
  uint32_t published = 0;
  // The first report, and the first after a silence longer than feedback_timeout_s (the link
  // was cut, the receiver restarted): what it covers says nothing about the link's capacity
  // (frames sent into a cut link, or before discovery), so it only sets a new baseline; so do
  // the reports of the resync_s after a silence (those written during a cut arrive queued when
  // the link returns, and cover the dead link).
  const bool silence = last_feedback_s_ >= 0.0 && t_s - last_feedback_s_ > p_.feedback_timeout_s;
  if (silence) resync_until_s_ = t_s + p_.resync_s;
  const bool first = last_feedback_s_ < 0.0 || silence || t_s < resync_until_s_;
  if (first) {
    have_last_seq_ = false;
    acc_published_ = acc_received_ = 0;
  }
  if (fb.frames_received > 0) {
    for (const auto& s : sent_)
      if (s.seq <= fb.last_seq && (have_last_seq_ ? s.seq > last_seq_ : s.seq >= fb.first_seq)) ++published;
    last_seq_ = fb.last_seq;
    have_last_seq_ = true;
  } else {
    for (const auto& s : sent_)
      if (s.t_s > t_s - fb.window_s) ++published;
    if (first && !sent_.empty()) {
      last_seq_ = sent_.back().seq;
      have_last_seq_ = true;
    }
  }
  const double dt = first ? 0.0 : std::min(t_s - last_feedback_s_, p_.feedback_timeout_s);
  last_feedback_s_ = t_s;
  if (first || fb.window_s <= 0.0) return pick(t_s);
  const uint32_t received = std::min(fb.frames_received, published);
  acc_published_ += published;
  acc_received_ += received;
  // A verdict needs enough frames (one lost frame of five is not a full link), except when
  // most frames are lost: then at once.
  const bool severe =
      acc_published_ >= kMinFramesForSevere &&
      static_cast<double>(acc_received_) < kSevereLossFrac * static_cast<double>(acc_published_);
  if (acc_published_ >= kFramesForVerdict || severe) {
    delivered_ = static_cast<double>(acc_received_) / static_cast<double>(acc_published_);
    acc_published_ = acc_received_ = 0;
    if (delivered_ < p_.loss_threshold_frac && t_s >= hold_until_s_) {
      // The link could not carry what was offered: back off from the stream's own rate (the
      // budget may lie far above it); twice the step when most frames were lost.
      const double offered = estimate_kbit_s(level_);
      const double factor = severe ? p_.decrease_factor * p_.decrease_factor : p_.decrease_factor;
      budget_kbit_s_ = std::min(budget_kbit_s_, offered > 0.0 ? offered : budget_kbit_s_) * factor;
      hold_until_s_ = t_s + kHoldAfterDecreaseS;
      // Growth then stops short of the rate that failed until probe_interval_s has passed, so
      // that the stream probes for more now and then instead of on every cycle of growth.
      const double ceiling = kCeilingFraction * offered;
      ceiling_kbit_s_ = t_s < ceiling_until_s_ ? std::min(ceiling_kbit_s_, ceiling) : ceiling;
      ceiling_until_s_ = t_s + p_.probe_interval_s;
    }
  }
  // Growth on every clean report while the last verdict was clean too.
  if (published >= kMinFramesForGrowth && delivered_ >= p_.recover_threshold_frac &&
      static_cast<double>(received) >= p_.recover_threshold_frac * static_cast<double>(published)) {
    const double cap = t_s < ceiling_until_s_ ? std::max(ceiling_kbit_s_, budget_kbit_s_) : p_.max_kbit_s;
    budget_kbit_s_ = std::min(budget_kbit_s_ + p_.increase_kbit_s_per_s * dt, cap);
  }
  budget_kbit_s_ = std::clamp(budget_kbit_s_, p_.min_kbit_s, p_.max_kbit_s);
  return pick(t_s);
}

bool VideoBudget::tick(double t_s) { return pick(t_s); }

}  // namespace cohelm::vehicle_io::video
