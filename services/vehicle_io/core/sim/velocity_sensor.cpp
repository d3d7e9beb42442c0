#include "services/vehicle_io/core/sim/velocity_sensor.hpp"

#include <cmath>
#include <stdexcept>

namespace cohelm::vehicle_io::sim {

bool parse_velocity_sensor(const std::string& name, VelocitySensorKind& out) {
  if (name == "ideal") {
    out = VelocitySensorKind::kIdeal;
  } else if (name == "dvl") {
    out = VelocitySensorKind::kDvl;
  } else if (name == "none") {
    out = VelocitySensorKind::kNone;
  } else {
    return false;
  }
  return true;
}

const char* to_string(VelocitySensorKind k) {
  switch (k) {
    case VelocitySensorKind::kIdeal:
      return "ideal";
    case VelocitySensorKind::kDvl:
      return "dvl";
    case VelocitySensorKind::kNone:
      return "none";
  }
  return "?";
}

namespace {
void check(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("velocity sensor: ") + what);
}
}  // namespace

void validate(const VelocitySensorParams& p) {
  check(p.dvl_rate_hz >= 1.0 && p.dvl_rate_hz <= 100.0, "dvl_rate_hz must be in [1, 100] Hz");
  check(p.dvl_noise_m_s >= 0.0 && p.dvl_noise_m_s <= 0.5, "dvl_noise_m_s must be in [0, 0.5] m/s");
  check(std::abs(p.dvl_bias_m_s) <= 0.2, "dvl_bias_m_s must be in [-0.2, 0.2] m/s");
  check(p.dvl_dropout_prob >= 0.0 && p.dvl_dropout_prob <= 1.0, "dvl_dropout_prob must be in [0, 1]");
  check(p.dvl_gain > 0.0 && p.dvl_gain <= 1.0, "dvl_gain must be in (0, 1]");
  check(p.accel_noise_m_s2_rthz >= 0.0 && p.accel_noise_m_s2_rthz <= 0.1,
        "accel_noise_m_s2_rthz must be in [0, 0.1] m/s^2/sqrt(Hz)");
  check(std::abs(p.accel_bias_m_s2) <= 0.5, "accel_bias_m_s2 must be in [-0.5, 0.5] m/s^2");
  check(p.gyro_noise_rad_s >= 0.0 && p.gyro_noise_rad_s <= 0.1, "gyro_noise_rad_s must be in [0, 0.1] rad/s");
  check(std::abs(p.gyro_bias_rad_s) <= 0.05, "gyro_bias_rad_s must be in [-0.05, 0.05] rad/s");
  check(p.model_time_s >= 0.1 && p.model_time_s <= 60.0, "model_time_s must be in [0.1, 60] s");
}

VelocityEstimator::VelocityEstimator(const VelocitySensorParams& p, const HydroParams& model,
                                     const BodyVelocity& start)
    : p_(p), model_(model), inertia_(inertia_diagonal(model)), rng_(p.seed), est_(start), model_nu_(start) {
  validate(p_);
}

void VelocityEstimator::step(double h, const BodyVelocity& before, const BodyVelocity& after,
                             const Tau& thrust) {
  if (!(h > 0.0) || !std::isfinite(h)) return;
  if (p_.kind == VelocitySensorKind::kIdeal) {
    est_ = after;
    return;
  }
  // The IMU: the specific force in the body frame over the step, nu' + (-r v, r u).
  const double r = 0.5 * (before.r_rad_s + after.r_rad_s);
  const double um = 0.5 * (before.u_m_s + after.u_m_s);
  const double vm = 0.5 * (before.v_m_s + after.v_m_s);
  const double acc_sigma = p_.accel_noise_m_s2_rthz / std::sqrt(h);
  const double ax =
      (after.u_m_s - before.u_m_s) / h - r * vm + p_.accel_bias_m_s2 + acc_sigma * rng_.normal();
  const double ay =
      (after.v_m_s - before.v_m_s) / h + r * um + p_.accel_bias_m_s2 + acc_sigma * rng_.normal();
  const double r_gyro = after.r_rad_s + p_.gyro_bias_rad_s + p_.gyro_noise_rad_s * rng_.normal();
  // Strapdown propagation of the estimate with the measured rates.
  double du = ax + r_gyro * est_.v_m_s;
  double dv = ay - r_gyro * est_.u_m_s;
  if (p_.kind == VelocitySensorKind::kNone) {
    // The hull model through the water under the thrust applied.
    const Tau d = damping_force(model_, model_nu_);
    const Tau c = coriolis_force(model_, model_nu_, model_nu_);
    model_nu_.u_m_s += h * (thrust.x_n - d.x_n - c.x_n) / inertia_.x_n;
    model_nu_.v_m_s += h * (thrust.y_n - d.y_n - c.y_n) / inertia_.y_n;
    model_nu_.r_rad_s = r_gyro;
    du += (model_nu_.u_m_s - est_.u_m_s) / p_.model_time_s;
    dv += (model_nu_.v_m_s - est_.v_m_s) / p_.model_time_s;
  }
  est_.u_m_s += h * du;
  est_.v_m_s += h * dv;
  est_.r_rad_s = r_gyro;
  if (p_.kind == VelocitySensorKind::kDvl) {
    since_fix_s_ += h;
    const double period = 1.0 / p_.dvl_rate_hz;
    if (since_fix_s_ + 1e-12 >= period) {
      since_fix_s_ -= period;
      if (rng_.uniform() < p_.dvl_dropout_prob) {
        ++dropouts_;
      } else {
        ++fixes_;
        const double fu = after.u_m_s + p_.dvl_bias_m_s + p_.dvl_noise_m_s * rng_.normal();
        const double fv = after.v_m_s + p_.dvl_bias_m_s + p_.dvl_noise_m_s * rng_.normal();
        est_.u_m_s += p_.dvl_gain * (fu - est_.u_m_s);
        est_.v_m_s += p_.dvl_gain * (fv - est_.v_m_s);
      }
    }
  }
}

}  // namespace cohelm::vehicle_io::sim
