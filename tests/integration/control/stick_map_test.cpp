// The live stick-map cross-check between the real control and haptic_console processes
// over DDS: control carries its stick_map.* in every control/guidance sample; the console
// compares them with its own, pulls the stick toward phi_d when they are equal, and refuses
// the guidance (no pull; one log line naming the key and both values) when they differ.
// Both run on the shipped deploy/config files; the test feeds vision/path and
// vehicle/state (ControlBus) and reads the console's operator/input. The console's
// simulated stick has no hand (--hand none) and a fixed forward deflection, so any lateral
// stick angle comes from the guidance force alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tests/integration/control/control_bus.hpp"

using namespace cohelm;
using namespace cohelm::testing;

namespace {

// The path seen 0.1 m to the left and 0.2 rad off: control asks for a clear yaw rate.
const PathMsg kPath = path_observation(true, 0.1, 0.2, 0.0);

std::unique_ptr<Process> start(const std::string& name, const std::vector<std::string>& args) {
  std::vector<std::string> argv{bin(name)};
  argv.insert(argv.end(), args.begin(), args.end());
  auto p = std::make_unique<Process>(name, argv);
  if (!p->wait_ready(std::chrono::seconds(30))) throw std::runtime_error(name + " did not get ready");
  return p;
}

std::unique_ptr<Process> start_console(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{
      "--hand", "none", "--set", "console.default_mode=cc", "--set", "sim.fixed_stick_x=0.5"};
  args.insert(args.end(), extra.begin(), extra.end());
  return start("haptic_console", args);
}

// The console's operator/input, taken in the test.
class InputWatch {
 public:
  explicit InputWatch(const dds::Participant& pp)
      : r_(pp, "operator/input", dds::Profile::Command, dds::QosConfig{}, true, 256) {}
  // Every sample of the next `seconds`: largest |phi_y_rad| and count.
  std::pair<double, int> max_abs_phi(double seconds) {
    double max_abs = 0.0;
    int n = 0;
    const double end = now_s() + seconds;
    while (now_s() < end) {
      r_.take_each([&](const cohelm_input_OperatorInput& m, const dds_sample_info_t&) {
        max_abs = std::max(max_abs, std::abs(m.phi_y_rad));
        ++n;
      });
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return {max_abs, n};
  }
  // Waits until |phi_y - target| < tol; the last phi_y seen.
  double wait_near(double target, double tol, double timeout_s) {
    double last = 0.0;
    const double end = now_s() + timeout_s;
    while (now_s() < end) {
      bool near = false;
      r_.take_each([&](const cohelm_input_OperatorInput& m, const dds_sample_info_t&) {
        last = m.phi_y_rad;
        near = near || std::abs(m.phi_y_rad - target) < tol;
      });
      if (near) return last;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return last;
  }

 private:
  dds::Reader<cohelm_input_OperatorInput> r_;
};

// control and the console running, fed with the path and the vehicle state, until control
// guides actively on a settled target.
struct Engaged {
  std::unique_ptr<Process> control;
  std::unique_ptr<Process> console;
  dds::Participant pp{dds::resolve_domain(std::nullopt)};
  InputWatch inputs{pp};
  ControlBus bus;
  double phi_d{0.0};  ///< control's target then, rad

  Engaged(const std::vector<std::string>& control_args, const std::vector<std::string>& console_args)
      : control(start("control", control_args)), console(start_console(console_args)) {
    bus.feed_vehicle(true);
    bus.feed_path(kPath);
    EXPECT_TRUE(bus.wait_until(
        [](const CommandMsg&, const StatusMsg& s, const GuidanceMsg& g) {
          return s.mode == cohelm_control_MODE_CC && g.active && g.blend == 1.0;
        },
        20.0, now_s()))
        << "control did not engage (the console's CC request, the path, the vehicle state)";
    const auto g = bus.last_guidance();
    phi_d = g ? g->msg.phi_d_rad : 0.0;
  }
};

}  // namespace

TEST(StickMapCheck, WithEqualMapsTheConsoleFollowsControlsGuidance) {
  Engaged e({}, {});
  auto& [control, console, pp, inputs, bus, phi_d] = e;
  ASSERT_GT(std::abs(phi_d), 0.02) << "control asks for a clear stick angle";

  // control's guidance carries its stick map: the shipped control.yaml's.
  const auto g = bus.last_guidance();
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->msg.stick_map_set);
  EXPECT_EQ(g->msg.stick_omega_max_rad_s, 0.5);
  EXPECT_EQ(g->msg.stick_phi_max_rad, 0.35);
  EXPECT_EQ(g->msg.stick_phi_deadband_rad, 0.02);
  EXPECT_EQ(g->msg.stick_rounding, 0.2);

  EXPECT_TRUE(
      console->wait_for("control/guidance: control's stick map is the console's", std::chrono::seconds(10)));
  // The guidance pulls the hand-less stick to phi_d.
  const double phi = inputs.wait_near(phi_d, 0.1 * std::abs(phi_d), 10.0);
  std::printf("phi_d %.4f rad, stick %.4f rad\n", phi_d, phi);
  EXPECT_NEAR(phi, phi_d, 0.1 * std::abs(phi_d)) << "the stick did not follow the guidance";
  EXPECT_EQ(console->count("refused|carries no stick map"), 0) << console->output();
  EXPECT_EQ(control->stop(), 0);
  EXPECT_EQ(console->stop(), 0);
}

TEST(StickMapCheck, WithADifferentRoundingTheConsoleRefusesTheGuidanceAndSaysSoOnce) {
  Engaged e({"--set", "stick_map.rounding=0.3"}, {});
  auto& [control, console, pp, inputs, bus, phi_d] = e;
  ASSERT_GT(std::abs(phi_d), 0.02) << "control asks for a clear stick angle: there is a pull to refuse";
  const auto g = bus.last_guidance();
  ASSERT_TRUE(g);
  EXPECT_EQ(g->msg.stick_rounding, 0.3);

  ASSERT_TRUE(
      console->wait_for("control/guidance refused: stick map differs from control's: stick_map\\.rounding "
                        "control 0\\.3 console "
                        "0\\.2",
                        std::chrono::seconds(10)))
      << console->output();
  // 3 s of active guidance at 50 Hz: no pull at all, and no second line.
  const auto [max_abs, n] = inputs.max_abs_phi(3.0);
  std::printf("refused: phi_d %.4f rad, largest |stick| %.6f rad over %d operator/input samples\n", phi_d,
              max_abs, n);
  EXPECT_GT(n, 150) << "the console kept publishing";
  EXPECT_LT(max_abs, 1e-3) << "the stick moved: the refused guidance pulled it";
  EXPECT_TRUE(bus.last_guidance()->msg.active) << "control kept guiding all along";
  EXPECT_EQ(console->count("stick map differs"), 1) << "logged once";
  EXPECT_EQ(control->stop(), 0);
  EXPECT_EQ(console->stop(), 0);
}

TEST(StickMapCheck, AConsoleWithADifferentDeadBandRefusesTooNamingBothValues) {
  auto control = start("control", {});
  auto console = start_console({"--set", "stick_map.phi_deadband_rad=0.03"});
  ControlBus bus;
  bus.feed_vehicle(true);
  bus.feed_path(kPath);
  EXPECT_TRUE(console->wait_for(
      "stick map differs from control's: stick_map\\.phi_deadband_rad control 0\\.02 console 0\\.03",
      std::chrono::seconds(15)))
      << console->output();
  EXPECT_EQ(console->stop(), 0);
}
