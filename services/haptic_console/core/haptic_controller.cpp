#include "services/haptic_console/core/haptic_controller.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {
namespace {

double sat(double v, double limit) { return std::clamp(v, -limit, limit); }

bool finite_sample(const GuidanceSample& g) {
  return std::isfinite(g.received_s) && std::isfinite(g.phi_d_rad) && std::isfinite(g.kp_n_rad) &&
         std::isfinite(g.kd_n_s_rad) && std::isfinite(g.blend);
}

}  // namespace

HapticController::HapticController(const HapticParams& p) : p_(p) {
  constexpr const char* kWhere = "haptic";
  require_key(p.force_max_n > 0.0 && p.force_max_n <= 10.0, kWhere, "force_max_n", "must be in (0, 10]");
  require_key(p.kp_max_n_rad > 0.0 && p.kp_max_n_rad <= 100.0, kWhere, "kp_max_n_rad", "must be in (0, 100]");
  require_key(p.kd_max_n_s_rad > 0.0 && p.kd_max_n_s_rad <= 5.0, kWhere, "kd_max_n_s_rad",
              "must be in (0, 5]");
  require_key(in_range(p.kp_n_rad, 0.0, p.kp_max_n_rad), kWhere, "kp_n_rad", "must be in [0, kp_max_n_rad]");
  require_key(in_range(p.kd_n_s_rad, 0.0, p.kd_max_n_s_rad), kWhere, "kd_n_s_rad",
              "must be in [0, kd_max_n_s_rad]");
  require_key(in_range(p.kd_min_n_s_rad, 0.0, p.kd_max_n_s_rad), kWhere, "kd_min_n_s_rad",
              "must be in [0, kd_max_n_s_rad]");
  require_key(in_range(p.centring_kp_n_rad, 0.0, 40.0), kWhere, "centring_kp_n_rad", "must be in [0, 40]");
  require_key(in_range(p.centring_kd_n_s_rad, 0.0, 1.5), kWhere, "centring_kd_n_s_rad",
              "must be in [0, 1.5]");
  require_key(in_range(p.centring_force_max_n, 0.0, p.force_max_n), kWhere, "centring_force_max_n",
              "must be in [0, force_max_n]");
  require_key(in_range(p.device_spring_comp_n_rad, 0.0, 20.0), kWhere, "device_spring_comp_n_rad",
              "must be in [0, 20]");
  require_key(in_range(p.guidance_timeout_s, 0.02, 1.0), kWhere, "guidance_timeout_s",
              "must be in [0.02, 1]");
  require_key(in_range(p.fade_time_s, 0.01, 2.0), kWhere, "fade_time_s", "must be in [0.01, 2]");
  require_key(in_range(p.guidance_filter_tc_s, 0.0, 0.2), kWhere, "guidance_filter_tc_s",
              "must be in [0, 0.2]");
}

HapticOutput HapticController::step(double t_s, double dt_s, const std::optional<GuidanceSample>& guidance,
                                    const StickState& stick, bool device_ok) {
  HapticOutput out;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) dt_s = 0.0;
  const double phi = std::isfinite(stick.phi_rad) ? stick.phi_rad : 0.0;
  const double rate = std::isfinite(stick.rate_rad_s) ? stick.rate_rad_s : 0.0;

  if (!device_ok || !std::isfinite(t_s)) {
    w_ = 0.0;
    out.phi_d_rad = phi_d_f_;
    return out;
  }

  bool fresh = false;
  double phi_d = phi_d_f_;
  double kp = kp_f_;
  double kd = kd_f_;
  double w_target = 0.0;
  if (guidance) {
    if (!finite_sample(*guidance)) {
      out.sample_rejected = true;
    } else {
      const double age = t_s - guidance->received_s;
      fresh = age >= -p_.guidance_timeout_s && age <= p_.guidance_timeout_s;
      if (fresh) {
        phi_d = guidance->phi_d_rad;
        kp = p_.use_guidance_gains ? std::clamp(guidance->kp_n_rad, 0.0, p_.kp_max_n_rad) : p_.kp_n_rad;
        kd = std::clamp(p_.use_guidance_gains ? guidance->kd_n_s_rad : p_.kd_n_s_rad, p_.kd_min_n_s_rad,
                        p_.kd_max_n_s_rad);
        if (guidance->active) w_target = p_.apply_blend ? std::clamp(guidance->blend, 0.0, 1.0) : 1.0;
      }
    }
  }

  // While the guidance has no weight its filter state is invisible, so restart it at the
  // new sample rather than sweeping from a value that may be seconds old.
  if (w_ <= 0.0 && w_target > 0.0) {
    phi_d_f_ = phi_d;
    kp_f_ = kp;
    kd_f_ = kd;
  } else if (p_.guidance_filter_tc_s > 0.0) {
    const double a = dt_s / (p_.guidance_filter_tc_s + dt_s);
    phi_d_f_ += a * (phi_d - phi_d_f_);
    kp_f_ += a * (kp - kp_f_);
    kd_f_ += a * (kd - kd_f_);
  } else {
    phi_d_f_ = phi_d;
    kp_f_ = kp;
    kd_f_ = kd;
  }

  const double max_dw = dt_s / p_.fade_time_s;
  w_ += std::clamp(w_target - w_, -max_dw, max_dw);

  const double f_g =
      sat(kp_f_ * (phi_d_f_ - phi) - kd_f_ * rate + p_.device_spring_comp_n_rad * phi_d_f_, p_.force_max_n);
  const double f_c =
      sat(-p_.centring_kp_n_rad * phi - p_.centring_kd_n_s_rad * rate, p_.centring_force_max_n);
  const double f = w_ * f_g + (1.0 - w_) * f_c;

  out.motor_force_n = sat(f, p_.force_max_n);
  out.guidance_force_n = f_g;
  out.centring_force_n = f_c;
  out.weight = w_;
  out.phi_d_rad = phi_d_f_;
  out.kp_n_rad = kp_f_;
  out.kd_n_s_rad = kd_f_;
  out.guidance_fresh = fresh;
  out.saturated = std::abs(f) >= p_.force_max_n;
  return out;
}

}  // namespace cohelm::haptic_console
