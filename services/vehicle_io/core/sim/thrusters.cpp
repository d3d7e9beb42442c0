#include "services/vehicle_io/core/sim/thrusters.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cohelm::vehicle_io::sim {

namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

ThrustAllocator::ThrustAllocator(const ThrusterParams& params) : params_(params) {
  Eigen::Matrix<double, 3, 4> b;
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    const ThrusterSpec& t = params.layout[i];
    if (!finite_positive(t.max_forward_n) || !finite_positive(t.max_reverse_n)) {
      throw std::invalid_argument("thruster limits must be positive and finite");
    }
    const double c = std::cos(t.angle_rad);
    const double s = std::sin(t.angle_rad);
    const auto col = static_cast<Eigen::Index>(i);
    b(0, col) = c;
    b(1, col) = s;
    b(2, col) = t.x_m * s - t.y_m * c;
  }
  const Eigen::Matrix3d bbt = b * b.transpose();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(bbt);
  lu.setThreshold(1e-9);
  if (lu.rank() < 3) throw std::invalid_argument("thruster layout cannot produce every [X, Y, N]");
  const Eigen::Matrix<double, 4, 3> pinv = b.transpose() * lu.inverse();
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      b_[j][i] = b(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i));
      pinv_[i][j] = pinv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
  }
}

Thrusts ThrustAllocator::solve(const Tau& t) const {
  Thrusts out{};
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    out[i] = pinv_[i][0] * t.x_n + pinv_[i][1] * t.y_n + pinv_[i][2] * t.n_nm;
  }
  return out;
}

Tau ThrustAllocator::force(const Thrusts& t) const {
  Tau f{};
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    f.x_n += b_[0][i] * t[i];
    f.y_n += b_[1][i] * t[i];
    f.n_nm += b_[2][i] * t[i];
  }
  return f;
}

double ThrustAllocator::max_scale(const Thrusts& base, const Thrusts& d) const {
  double s = 1.0;
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    const ThrusterSpec& t = params_.layout[i];
    if (d[i] > 0.0) {
      s = std::min(s, (t.max_forward_n - base[i]) / d[i]);
    } else if (d[i] < 0.0) {
      s = std::min(s, (-t.max_reverse_n - base[i]) / d[i]);
    }
  }
  return std::max(s, 0.0);
}

Allocation ThrustAllocator::allocate(const Tau& desired) const {
  Allocation a;
  if (!std::isfinite(desired.x_n) || !std::isfinite(desired.y_n) || !std::isfinite(desired.n_nm)) {
    a.yaw_scale = 0.0;
    a.translation_scale = 0.0;
    a.saturated = true;
    return a;
  }
  const Thrusts yaw = solve({0.0, 0.0, desired.n_nm});
  const Thrusts zero{};
  a.yaw_scale = max_scale(zero, yaw);
  Thrusts base{};
  for (std::size_t i = 0; i < kThrusterCount; ++i) base[i] = a.yaw_scale * yaw[i];
  const Thrusts trans = solve({desired.x_n, desired.y_n, 0.0});
  a.translation_scale = max_scale(base, trans);
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    const ThrusterSpec& t = params_.layout[i];
    // The clamp only removes rounding beyond a limit; the scales already keep it inside.
    a.thrust_n[i] = std::clamp(base[i] + a.translation_scale * trans[i], -t.max_reverse_n, t.max_forward_n);
  }
  a.achieved = force(a.thrust_n);
  a.saturated = a.yaw_scale < 1.0 || a.translation_scale < 1.0;
  return a;
}

ThrusterBank::ThrusterBank(const ThrusterParams& params) : params_(params) {}

void ThrusterBank::step(const Thrusts& command_n, double dt_s) {
  const double k = params_.time_constant_s > 0.0 ? 1.0 - std::exp(-dt_s / params_.time_constant_s) : 1.0;
  for (std::size_t i = 0; i < kThrusterCount; ++i) {
    const ThrusterSpec& t = params_.layout[i];
    const double c =
        std::isfinite(command_n[i]) ? std::clamp(command_n[i], -t.max_reverse_n, t.max_forward_n) : 0.0;
    thrust_[i] += k * (c - thrust_[i]);
  }
}

}  // namespace cohelm::vehicle_io::sim
