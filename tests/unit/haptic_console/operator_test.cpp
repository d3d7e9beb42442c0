// The simulated operator in closed loop with the console and a kinematic vehicle
// (v_xi = V cos beta, v_eta = V sin beta, w = h(phi_y)), stepped at 1 kHz.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "services/haptic_console/core/population.hpp"
#include "tests/unit/haptic_console/sim_support.hpp"

namespace hc = cohelm::haptic_console;
using cohelm::geometry::kPi;
using cohelm::geometry::Path;
using cohelm::geometry::PathError;
using cohelm::geometry::Pose2;
using hc::testing::Kinematic;
using hc::testing::RunConfig;
using hc::testing::RunStats;

namespace {

Path straight() { return Path({0, 0, 0}, {{30.0, 0.0}}); }
// Line, half circle of radius 1 m to the left, line back: the paper's U without its gaps.
Path u_path() { return Path({0, 0, 0}, {{2.0, 0.0}, {kPi, 1.0}, {2.0, 0.0}}); }

RunStats run(const hc::OperatorParams& p, hc::OperatorWorld w, Pose2 q0, RunConfig rc,
             std::vector<hc::Recognition>* recognitions = nullptr) {
  hc::SimConsole con;
  hc::SimOperator op(p, std::move(w), con.yaw_map(), con.speed_map());
  Kinematic veh{q0, {}, 0.0};
  const RunStats st = hc::testing::run_closed_loop(op, con, veh, rc);
  if (recognitions) *recognitions = op.recognitions();
  return st;
}

hc::OperatorParams seeded(std::uint64_t seed) {
  hc::OperatorParams p;
  p.noise_seed = seed;
  return p;
}

// A stand-in for control's law (not the paper's; only so the console sees guidance that
// aligns the heading and a direction of translation that slides onto the path).
std::pair<double, double> stand_in_law(const PathError& pe, double v) {
  const hc::YawMap h;
  const double u = std::clamp(1.2 * pe.err.e3 + pe.proj.curvature_1_m * v, -0.5, 0.5);
  return {h.phi(u), std::atan(3.0 * pe.err.e2)};
}

}  // namespace

// MC, straight path, 60 s, five noise seeds. Started on the path: measured max |e2| 8-14 mm.
// Started 0.15 m off: from 10 s on within 6-14 mm (measured).
TEST(SimOperatorMC, KeepsAStraightPath) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    RunConfig rc;
    rc.duration_s = 60.0;
    const RunStats on = run(seeded(seed), {straight(), {}, {}}, {0.0, 0.0, 0.0}, rc);
    RecordProperty("max_e2_on_path_m_seed" + std::to_string(seed), std::to_string(on.max_abs_e2_m));
    EXPECT_LT(on.max_abs_e2_m, 0.02);
    EXPECT_GT(on.final_s_m, 9.0);  // it also drives: ~0.19 m/s

    rc.settle_s = 10.0;
    const RunStats off = run(seeded(seed), {straight(), {}, {}}, {0.0, -0.15, 0.0}, rc);
    RecordProperty("max_e2_after_10s_m_seed" + std::to_string(seed), std::to_string(off.max_abs_e2_after_m));
    EXPECT_LT(off.max_abs_e2_after_m, 0.02);
  }
}

// MC, the U (line 2 m, arc radius 1 m, line 2 m): measured max |e2| 2.8-3.5 cm and RMS
// 13-14 mm over five seeds; it reaches the end and stops there within 50 s.
TEST(SimOperatorMC, KeepsTheUPathAndStopsAtItsEnd) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    RunConfig rc;
    rc.duration_s = 50.0;
    const RunStats st = run(seeded(seed), {u_path(), {}, {}}, {0.0, 0.0, 0.0}, rc);
    RecordProperty("max_e2_m_seed" + std::to_string(seed), std::to_string(st.max_abs_e2_m));
    RecordProperty("rms_e2_m_seed" + std::to_string(seed), std::to_string(st.rms_e2_m));
    EXPECT_LT(st.max_abs_e2_m, 0.045);
    EXPECT_LT(st.rms_e2_m, 0.018);
    EXPECT_GT(st.final_s_m, u_path().length() - 0.1);
  }
}

// Sixteen participants drawn from the default population all drive the U in MC: measured
// max |e2| 3.1-9.6 cm (2.8-6.9 cm when the population cruised at 0.2 m/s instead of 0.27).
TEST(SimOperatorMC, DrawnParticipantsKeepTheUPath) {
  const auto pop = hc::draw_population(hc::PopulationSpec{}, 42, 16);
  for (std::size_t i = 0; i < pop.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "participant " << i);
    RunConfig rc;
    rc.duration_s = 60.0;
    const RunStats st = run(pop[i], {u_path(), {}, {}}, {0.0, 0.0, 0.0}, rc);
    RecordProperty("max_e2_m_p" + std::to_string(i), std::to_string(st.max_abs_e2_m));
    EXPECT_LT(st.max_abs_e2_m, 0.11);
    EXPECT_GT(st.final_s_m, 5.0);
  }
}

// A 1 m gap in a straight path: for a while no tape is in view ahead; the operator steers
// along the remembered line and picks the tape up again. Measured: 3.6 s without tape in
// view, max |e2| 8.5 mm.
TEST(SimOperatorMC, BridgesAGapFromMemory) {
  RunConfig rc;
  rc.duration_s = 30.0;
  double blind_s = 0.0;
  rc.trace = [&](double, const PathError&, const hc::AssistState&, const hc::OperatorOutputs& o,
                 const hc::ConsoleOutputs&) { blind_s += o.sees_path ? 0.0 : 1e-3; };
  const RunStats st = run(seeded(3), {straight(), {{2.0, 3.0}}, {}}, {0.0, 0.0, 0.0}, rc);
  RecordProperty("blind_s", std::to_string(blind_s));
  RecordProperty("max_e2_m", std::to_string(st.max_abs_e2_m));
  EXPECT_GT(blind_s, 2.0);
  EXPECT_LT(st.max_abs_e2_m, 0.02);
  EXPECT_GT(st.final_s_m, 4.0);
}

// The reaction delay is real: the vehicle is moved 0.1 m sideways at t = 3 s (noise off);
// the operator's yaw request answers no earlier than 3 s + delay and no later than one
// video frame after that.
TEST(SimOperatorMC, AnswersAfterItsReactionDelay) {
  hc::OperatorParams p;
  p.perception_noise_rad = 0.0;
  p.reaction_delay_s = 0.3;
  hc::SimConsole con;
  hc::SimOperator op(p, {straight(), {}, {}}, con.yaw_map(), con.speed_map());
  double first_answer = -1.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 1e-3;
    const Pose2 q{0.2 * t, t >= 3.0 ? 0.1 : 0.0, 0.0};
    const hc::OperatorOutputs o = op.step(1e-3, {t, q, {0.2, 0.0}, 0.0, con.stick(), {}});
    if (t < 3.0) {
      ASSERT_EQ(o.omega_want_rad_s, 0.0) << t;
    }
    if (t >= 3.0 && first_answer < 0.0 && o.omega_want_rad_s < -0.05) first_answer = t;
  }
  RecordProperty("answer_after_s", std::to_string(first_answer - 3.0));
  EXPECT_GE(first_answer, 3.3);
  EXPECT_LE(first_answer, 3.3 + 1.0 / 30.0 + 2e-3);
}

// CC with working guidance: the operator lets it work (compliant arm), the stick follows
// phi_d and the system slides the vehicle onto the path. Measured: compliant all the time,
// mean |hand force| 0.06 N, |e2| below 0.1 mm from 15 s on (from 0.1 m).
TEST(SimOperatorCC, LetsWorkingGuidanceWork) {
  RunConfig rc;
  rc.duration_s = 40.0;
  rc.mode = hc::ControlMode::kCooperative;
  rc.guidance = stand_in_law;
  rc.settle_s = 15.0;
  double compliant_s = 0.0;
  rc.trace = [&](double, const PathError&, const hc::AssistState&, const hc::OperatorOutputs& o,
                 const hc::ConsoleOutputs&) { compliant_s += o.engagement == 0.0 ? 1e-3 : 0.0; };
  const RunStats st = run(seeded(1), {straight(), {}, {}}, {0.0, -0.1, 0.0}, rc);
  RecordProperty("compliant_share", std::to_string(compliant_s / rc.duration_s));
  RecordProperty("mean_hand_n", std::to_string(st.mean_abs_hand_n));
  RecordProperty("max_e2_after_15s_m", std::to_string(st.max_abs_e2_after_m));
  EXPECT_GT(compliant_s / rc.duration_s, 0.95);
  EXPECT_LT(st.mean_abs_hand_n, 0.2);
  EXPECT_LT(st.max_abs_e2_after_m, 0.002);
}

// CC on the U with two gaps in which control switches the assistance off: whenever it is
// off the operator steers itself (engaged arm). Measured: 7.7 s off; compliant 90 % of the
// time it is on (it overrides the stand-in law, which does not anticipate the arc, at the
// curve's ends); max |e2| 6.5 cm.
TEST(SimOperatorCC, SteersItselfWhereTheAssistanceIsOff) {
  auto avail = [](double s) { return !(s > 1.0 && s < 1.5) && !(s > 4.0 && s < 4.6); };
  RunConfig rc;
  rc.duration_s = 45.0;
  rc.mode = hc::ControlMode::kCooperative;
  rc.guidance = stand_in_law;
  rc.assist_available = avail;
  double off_s = 0.0;
  double off_engaged_s = 0.0;
  double on_compliant_s = 0.0;
  double on_s = 0.0;
  rc.trace = [&](double t, const PathError&, const hc::AssistState& as, const hc::OperatorOutputs& o,
                 const hc::ConsoleOutputs&) {
    if (t < 1.0) return;
    if (!as.active) {
      off_s += 1e-3;
      off_engaged_s += o.engagement == 1.0 ? 1e-3 : 0.0;
    } else {
      on_s += 1e-3;
      on_compliant_s += o.engagement == 0.0 ? 1e-3 : 0.0;
    }
  };
  const RunStats st = run(seeded(2), {u_path(), {{1.0, 1.5}, {4.0, 4.6}}, {}}, {0.0, 0.0, 0.0}, rc);
  RecordProperty("off_s", std::to_string(off_s));
  RecordProperty("on_compliant_share", std::to_string(on_compliant_s / on_s));
  RecordProperty("max_e2_m", std::to_string(st.max_abs_e2_m));
  EXPECT_GT(off_s, 5.0);
  EXPECT_DOUBLE_EQ(off_engaged_s, off_s);
  EXPECT_GT(on_compliant_s / on_s, 0.85);
  EXPECT_LT(st.max_abs_e2_m, 0.08);
  EXPECT_GT(st.final_s_m, u_path().length() - 0.1);
}

// CC with guidance that is silently wrong (it always pulls to +0.3 rad, at 15 N/rad): the
// operator trusts the guidance until what it sees looks wrong (|e2| > concern_e2_m or
// |e3| > concern_e3_rad), then overpowers the saturated motor, and after assist_off_after_s
// of fighting it holds the assistance-off button. Measured: intervenes at 1.55 s, button at
// 6.55 s, max |e2| 9.9 cm (without the trust condition: 0.5 s and 2.1 cm, but it then also
// fought correct guidance at every curve entrance).
TEST(SimOperatorCC, OverridesWrongGuidanceAndSwitchesItOff) {
  RunConfig rc;
  rc.duration_s = 30.0;
  rc.mode = hc::ControlMode::kCooperative;
  rc.guidance = [](const PathError&, double) { return std::pair<double, double>{0.3, 0.0}; };
  // Stiff guidance, so the motor saturates and the hand has to be stronger than it.
  rc.guidance_kp_n_rad = 15.0;
  rc.guidance_kd_n_s_rad = 0.55;
  double first_intervention = -1.0;
  double first_button = -1.0;
  rc.trace = [&](double t, const PathError&, const hc::AssistState&, const hc::OperatorOutputs& o,
                 const hc::ConsoleOutputs&) {
    if (o.intervening && first_intervention < 0.0) first_intervention = t;
    if (o.assist_off && first_button < 0.0) first_button = t;
  };
  const hc::OperatorParams p = seeded(4);
  const RunStats st = run(p, {straight(), {}, {}}, {0.0, 0.0, 0.0}, rc);
  RecordProperty("first_intervention_s", std::to_string(first_intervention));
  RecordProperty("first_button_s", std::to_string(first_button));
  RecordProperty("max_e2_m", std::to_string(st.max_abs_e2_m));
  // It disagrees from the first cycle on (it wants the centre, the motor pulls left), but
  // takes over only once the heading error it sees exceeds its concern, plus the dwell.
  EXPECT_GE(first_intervention, p.disagree_dwell_s + 0.5);
  EXPECT_LT(first_intervention, 2.5);
  EXPECT_NEAR(first_button, first_intervention + p.assist_off_after_s, 0.01);
  EXPECT_GT(st.max_abs_hand_n, 3.5);  // it pushes harder than the motor can
  EXPECT_LT(st.max_abs_e2_m, 0.15);
}

// Targets beside the U at both ends of the arc: each is glanced at once, fully (1.1 s for
// three slits), and the glances cost tracking accuracy: with the same noise seed the RMS
// of e2 is larger than with glances disabled, for every seed (measured +6.2 % to +9.0 %).
// Steering right after an initial 0.1 m offset, a glance makes the recovery slower
// (RMS over the first 5 s measured +12 %).
TEST(SimOperatorGlances, HappenAndDegradeSteering) {
  const Path path = u_path();
  std::vector<hc::Target> targets;
  for (double s : {2.2, 2.0 + kPi + 0.2}) {
    targets.push_back({cohelm::geometry::body_to_world(path.pose_at(s), {0.0, -0.45}), 0.08, 3});
  }
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    RunConfig rc;
    rc.duration_s = 45.0;
    std::vector<hc::Recognition> rec;
    hc::OperatorParams p = seeded(seed);
    const RunStats with = run(p, {path, {}, targets}, {0.0, 0.0, 0.0}, rc, &rec);
    p.glances_enabled = false;
    const RunStats without = run(p, {path, {}, targets}, {0.0, 0.0, 0.0}, rc);
    ASSERT_EQ(rec.size(), 2u);
    for (const hc::Recognition& r : rec) {
      EXPECT_TRUE(r.complete);
      EXPECT_NEAR(r.t_end_s - r.t_start_s, 0.8 + 3 * 0.1, 2e-3);
    }
    EXPECT_NEAR(with.time_glancing_s, 2.2, 0.01);
    EXPECT_EQ(without.recognised, 0u);
    RecordProperty("rms_ratio_seed" + std::to_string(seed), std::to_string(with.rms_e2_m / without.rms_e2_m));
    EXPECT_GT(with.rms_e2_m, without.rms_e2_m * 1.04);
  }

  RunConfig rc;
  rc.duration_s = 6.0;
  rc.window_to_s = 5.0;
  const hc::OperatorWorld w{straight(), {}, {{{0.3, 0.5}, 0.08, 2}}};
  hc::OperatorParams p = seeded(1);
  const RunStats with = run(p, w, {0.0, -0.1, 0.0}, rc);
  p.glances_enabled = false;
  const RunStats without = run(p, w, {0.0, -0.1, 0.0}, rc);
  RecordProperty("window_rms_ratio", std::to_string(with.rms_e2_in_window_m / without.rms_e2_in_window_m));
  EXPECT_EQ(with.recognised, 1u);
  EXPECT_GT(with.rms_e2_in_window_m, 1.1 * without.rms_e2_in_window_m);
}

// 80 targets along a long straight path, judged right with probability 0.7: measured 54
// right; all glances complete; the slit counts judged wrong are off by one.
TEST(SimOperatorGlances, JudgesRightWithItsProbability) {
  std::vector<hc::Target> targets;
  for (int i = 0; i < 80; ++i) targets.push_back({{1.0 + 0.35 * i, 0.45}, 0.08, 2 + i % 2});
  hc::OperatorParams p = seeded(7);
  p.p_correct = 0.7;
  RunConfig rc;
  rc.duration_s = 200.0;
  std::vector<hc::Recognition> rec;
  run(p, {Path({0, 0, 0}, {{40.0, 0.0}}), {}, targets}, {0.0, 0.0, 0.0}, rc, &rec);
  ASSERT_EQ(rec.size(), 80u);
  int right = 0;
  for (const hc::Recognition& r : rec) {
    EXPECT_TRUE(r.complete);
    right += r.correct ? 1 : 0;
    EXPECT_EQ(r.correct, r.judged_slits == r.true_slits);
    EXPECT_LE(std::abs(r.judged_slits - r.true_slits), 1);
  }
  RecordProperty("right", right);
  // 80 Bernoulli(0.7) draws: mean 56, standard deviation 4.1; +-3 sd.
  EXPECT_GE(right, 44);
  EXPECT_LE(right, 68);
}

// Same participant, same inputs: the same run to the bit. Another seed: another run.
TEST(SimOperator, DeterministicForASeed) {
  RunConfig rc;
  rc.duration_s = 20.0;
  const RunStats a = run(seeded(11), {u_path(), {}, {}}, {0.0, -0.05, 0.0}, rc);
  const RunStats b = run(seeded(11), {u_path(), {}, {}}, {0.0, -0.05, 0.0}, rc);
  const RunStats c = run(seeded(12), {u_path(), {}, {}}, {0.0, -0.05, 0.0}, rc);
  EXPECT_EQ(a.rms_e2_m, b.rms_e2_m);
  EXPECT_EQ(a.final_s_m, b.final_s_m);
  EXPECT_EQ(a.mean_abs_hand_n, b.mean_abs_hand_n);
  EXPECT_NE(a.rms_e2_m, c.rms_e2_m);
}

TEST(SimOperator, RejectsBadParametersAndWorlds) {
  const hc::YawMap h;
  const hc::SpeedMap m;
  hc::OperatorParams p;
  p.preview_m = 0.9;  // beyond what the camera shows
  EXPECT_THROW(hc::SimOperator(p, {straight(), {}, {}}, h, m), std::invalid_argument);
  EXPECT_THROW(hc::SimOperator({}, {Path{}, {}, {}}, h, m), std::invalid_argument);
  EXPECT_THROW(hc::SimOperator({}, {straight(), {{3.0, 2.0}}, {}}, h, m), std::invalid_argument);
  EXPECT_NO_THROW(hc::SimOperator({}, {straight(), {{2.0, 3.0}}, {}}, h, m));
}
