// GroundTruth -> the sim/truth sample, for every publisher of it (vehicle_io's sim backend,
// ardusub_sim --bus).
#pragma once

#include <cstdint>

#include "common/dds/typed.hpp"
#include "services/vehicle_io/backend.hpp"

namespace cohelm::vehicle_io {

inline cohelm_sim_SimTruth to_truth_msg(const GroundTruth& t, std::int64_t stamp_ns) {
  cohelm_sim_SimTruth s{};
  s.stamp_ns = stamp_ns;
  s.sim_time_s = t.time_s;
  s.x_m = t.pose.x;
  s.y_m = t.pose.y;
  s.theta_rad = t.pose.theta;
  s.u_m_s = t.u_m_s;
  s.v_m_s = t.v_m_s;
  s.r_rad_s = t.r_rad_s;
  s.s_m = t.s_m;
  s.e1_m = t.e1_m;
  s.e2_m = t.e2_m;
  s.e3_rad = t.e3_rad;
  s.rho_1_m = t.rho_1_m;
  s.in_gap = t.in_gap;
  s.goal_reached = t.goal_reached;
  s.thrust_n_0 = t.thrust_n[0];
  s.thrust_n_1 = t.thrust_n[1];
  s.thrust_n_2 = t.thrust_n[2];
  s.thrust_n_3 = t.thrust_n[3];
  s.has_reference = t.has_reference;
  return s;
}

}  // namespace cohelm::vehicle_io
