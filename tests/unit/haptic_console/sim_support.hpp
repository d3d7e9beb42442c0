// Closed-loop harness for the tests: simulated operator + console (stick, haptic
// controller) + a kinematic vehicle, stepped at 1 kHz as the node will step them.
#pragma once

#include <cmath>
#include <functional>
#include <optional>

#include "common/geometry/path.hpp"
#include "services/haptic_console/core/console.hpp"
#include "services/haptic_console/core/sim_operator.hpp"

namespace cohelm::haptic_console::testing {

/// Unicycle with an optional lateral velocity: v_xi = V cos beta, v_eta = V sin beta,
/// w = omega; integrated exactly enough with 1 ms Euler steps.
struct Kinematic {
  geometry::Pose2 q;
  geometry::Vec2 v_body;
  double omega{0.0};

  void step(double dt, double v_xi, double v_eta, double w) {
    v_body = {v_xi, v_eta};
    omega = w;
    const geometry::Vec2 vw = geometry::rotate(v_body, q.theta);
    q.x += dt * vw.x;
    q.y += dt * vw.y;
    q.theta = geometry::wrap_pi(q.theta + dt * w);
  }
};

struct RunStats {
  double max_abs_e2_m{0.0};
  double rms_e2_m{0.0};
  double max_abs_e2_after_m{0.0};  ///< after the settle window
  double rms_e2_in_window_m{0.0};  ///< over the window the caller asks for
  double final_s_m{0.0};
  double time_glancing_s{0.0};
  double max_abs_hand_n{0.0};
  double mean_abs_hand_n{0.0};
  std::size_t recognised{0};
};

/// Guidance law stand-in for CC runs (control's real law lives in services/control):
/// returns (phi_d, beta) for the true errors; beta is the direction of translation.
using GuidanceLaw = std::function<std::pair<double, double>(const geometry::PathError&, double v)>;

struct RunConfig {
  double duration_s{60.0};
  double dt_s{1e-3};
  double settle_s{0.0};  ///< max_abs_e2_after_m ignores t < settle_s
  double window_from_s{0.0};
  double window_to_s{1e9};
  ControlMode mode{ControlMode::kManual};
  /// Gains the stand-in control sends (control's defaults), N/rad and N s/rad.
  double guidance_kp_n_rad{4.0};
  double guidance_kd_n_s_rad{0.1};
  GuidanceLaw guidance;                            ///< CC only
  std::function<bool(double s)> assist_available;  ///< CC: false -> assistance off (gaps)
  /// Called every step after the console (for traces while tuning a test).
  std::function<void(double t, const geometry::PathError&, const AssistState&, const OperatorOutputs&,
                     const ConsoleOutputs&)>
      trace;
};

inline RunStats run_closed_loop(SimOperator& op, SimConsole& console, Kinematic& veh, const RunConfig& rc) {
  RunStats st;
  const geometry::Path& path = op.world().path;
  const int n = static_cast<int>(std::lround(rc.duration_s / rc.dt_s));
  double sum_e2 = 0.0;
  double sum_win = 0.0;
  int n_win = 0;
  double sum_hand = 0.0;
  std::optional<double> hint;
  OperatorOutputs oo;
  for (int k = 0; k < n; ++k) {
    const double t = k * rc.dt_s;
    // The paper's reference point (lateral-axis crossing) within 0.5 m, else the closest
    // point: past the end of a U the axis would cross the other leg 2 m away.
    const geometry::PathError pe = geometry::path_error(path, veh.q, hint, 0.5);
    hint = pe.proj.s_m;
    const double e2 = pe.err.e2;
    sum_e2 += e2 * e2;
    st.max_abs_e2_m = std::max(st.max_abs_e2_m, std::abs(e2));
    if (t >= rc.settle_s) st.max_abs_e2_after_m = std::max(st.max_abs_e2_after_m, std::abs(e2));
    if (t >= rc.window_from_s && t < rc.window_to_s) {
      sum_win += e2 * e2;
      ++n_win;
    }

    AssistState as;
    as.mode = rc.mode;
    std::optional<GuidanceSample> g;
    double beta = 0.0;
    const double v = console.speed_map().speed(oo.stick_x);
    if (rc.mode == ControlMode::kCooperative) {
      const bool avail = (!rc.assist_available || rc.assist_available(pe.proj.s_m)) && !oo.assist_off;
      as.active = avail;
      as.reason = avail ? AssistReason::kActive
                        : (oo.assist_off ? AssistReason::kOperatorOff : AssistReason::kPathInvalid);
      if (avail) {
        const auto [phi_d, b] = rc.guidance(pe, v);
        as.phi_d_rad = phi_d;
        beta = b;
        g = GuidanceSample{t, phi_d, rc.guidance_kp_n_rad, rc.guidance_kd_n_s_rad, true, 1.0};
      } else {
        g = GuidanceSample{t, 0.0, rc.guidance_kp_n_rad, rc.guidance_kd_n_s_rad, false, 0.0};
      }
    } else {
      as.reason = AssistReason::kManualMode;
    }

    OperatorInputs oi{t, veh.q, veh.v_body, veh.omega, console.stick(), as};
    oo = op.step(rc.dt_s, oi);
    st.max_abs_hand_n = std::max(st.max_abs_hand_n, std::abs(oo.hand_force_n));
    sum_hand += std::abs(oo.hand_force_n);
    if (oo.glancing) st.time_glancing_s += rc.dt_s;

    ConsoleInputs ci;
    ci.t_s = t;
    ci.guidance = g;
    ci.hand_force_n = oo.hand_force_n;
    ci.hand_inertia_kg_m2 = oo.hand_inertia_kg_m2;
    ci.stick_x = oo.stick_x;
    ci.assist_off = oo.assist_off;
    const ConsoleOutputs co = console.step(rc.dt_s, ci);
    if (rc.trace) rc.trace(t, pe, as, oo, co);
    veh.step(rc.dt_s, co.speed_m_s * std::cos(beta), co.speed_m_s * std::sin(beta), co.omega_d_rad_s);
  }
  st.rms_e2_m = std::sqrt(sum_e2 / n);
  st.rms_e2_in_window_m = n_win > 0 ? std::sqrt(sum_win / n_win) : 0.0;
  st.mean_abs_hand_n = sum_hand / n;
  st.final_s_m = geometry::path_error(path, veh.q, hint, 0.5).proj.s_m;
  st.recognised = op.recognitions().size();
  return st;
}

}  // namespace cohelm::haptic_console::testing
