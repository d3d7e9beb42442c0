// The config libraries of control, vehicle_io and haptic_console, linked without their
// nodes: the deployed files load, every key's range is enforced where describe() declares
// it, and the rules between keys come back from the cores as config::KeyError and leave as a
// ConfigError that names the key.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "services/control/control_config.hpp"
#include "services/haptic_console/haptic_console_config.hpp"
#include "services/vehicle_io/vehicle_io_config.hpp"

namespace cfg = cohelm::config;
namespace control = cohelm::control;
namespace hc = cohelm::haptic_console;
namespace vio = cohelm::vehicle_io;

namespace {

std::string deployed(const std::string& service) {
  return std::string(COHELM_SOURCE_DIR_FOR_TESTS) + "/deploy/config/" + service + ".yaml";
}

// The message of the ConfigError `f` throws ("" when it throws none).
template <class F>
std::string config_error(F f) {
  try {
    f();
  } catch (const cfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

control::Config control_with(const std::vector<std::string>& sets) {
  return cfg::load<control::Config>(deployed("control"), sets, &control::describe);
}
hc::Config console_with(const std::vector<std::string>& sets) {
  return cfg::load<hc::Config>(deployed("haptic_console"), sets, &hc::describe);
}

}  // namespace

TEST(ServiceConfigLibs, DeployedFilesLoadAndPassTheirChecks) {
  EXPECT_NO_THROW(control::core_params(control_with({})));
  EXPECT_NO_THROW(hc::validate(console_with({})));
  const auto v = cfg::load<vio::Config>(deployed("vehicle_io"), {}, &vio::describe);
  EXPECT_NO_THROW(vio::check_consistent(v, v.rate_factor));
  EXPECT_GT(vio::sim_params(v).camera.width_px, 0);
}

// Ranges open at zero are declared as such (no second check in the core).
TEST(ServiceConfigLibs, ControlRangesAreDeclaredOnceInDescribe) {
  const std::string e = config_error([] { control_with({"law.c0_1_s=0"}); });
  EXPECT_NE(e.find("law.c0_1_s"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 100]"), std::string::npos) << e;
  EXPECT_EQ(config_error([] { control_with({"law.c0_1_s=0.001"}); }), "");
  control::Config c;
  cfg::Binder b;
  control::describe(b, c);
  ASSERT_NE(b.find("timeouts.operator_timeout_s"), nullptr);
  EXPECT_EQ(b.find("timeouts.operator_timeout_s")->range, "(0, 5]");
}

TEST(ServiceConfigLibs, ControlRulesBetweenKeysNameTheKey) {
  const std::string e =
      config_error([] { control::core_params(control_with({"stick_map.phi_deadband_rad=0.3"})); });
  EXPECT_EQ(e.rfind("stick_map.phi_deadband_rad: ", 0), 0U) << e;
  const std::string f =
      config_error([] { control::core_params(control_with({"guidance.guidance_bridge_rad_s=0.2"})); });
  EXPECT_EQ(f.rfind("guidance.guidance_bridge_rad_s: ", 0), 0U) << f;
  const std::string g = config_error([] { control::core_params(control_with({"control.rate_hz=5"})); });
  EXPECT_EQ(g.rfind("control.rate_hz: ", 0), 0U) << g;
}

// The cores report the key they reject (config::KeyError), so the message starts with it.
TEST(ServiceConfigLibs, ConsoleRulesBetweenKeysNameTheKey) {
  struct Case {
    std::vector<std::string> sets;
    std::string key;
  };
  const std::vector<Case> cases{
      {{"haptic.kp_max_n_rad=2", "haptic.kp_n_rad=3"}, "haptic.kp_n_rad"},
      {{"haptic.centring_force_max_n=2", "haptic.force_max_n=1"}, "haptic.centring_force_max_n"},
      {{"operator.view_ahead_m=0.5", "operator.preview_m=0.8"}, "operator.preview_m"},
      {{"operator.arm.stiffness_n_rad=10", "operator.arm.compliant_stiffness_n_rad=20"},
       "operator.arm.compliant_stiffness_n_rad"},
      {{"stick_map.phi_deadband_rad=0.2"}, "stick_map.phi_deadband_rad"},
      {{"sdl.lateral_axis=1", "sdl.longitudinal_axis=1"}, "sdl.longitudinal_axis"},
      {{"loop.rate_hz=150", "console.publish_rate_hz=100"}, "loop.rate_hz"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string e = config_error([&] { hc::validate(console_with(c.sets)); });
    EXPECT_EQ(e.rfind(c.key + ": ", 0), 0U) << e;
  }
}

// validate() opens no device: with console.device sdl it runs here, where no joystick
// (and, in this binary, no SDL) exists.
TEST(ServiceConfigLibs, ConsoleValidateOpensNoDevice) {
  EXPECT_NO_THROW(hc::validate(console_with({"console.device=sdl"})));
}

TEST(ServiceConfigLibs, VehicleIoRulesBetweenKeysNameTheKey) {
  auto v = cfg::load<vio::Config>(deployed("vehicle_io"), {"rates.truth_hz=200", "rates.step_hz=100"},
                                  &vio::describe);
  const std::string e = config_error([&] { vio::check_consistent(v, 1.0); });
  EXPECT_EQ(e.rfind("rates.truth_hz: ", 0), 0U) << e;
}
