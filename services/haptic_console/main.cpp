// The haptic_console service: the operator's joystick over DDS (console_node.hpp).
#include "services/haptic_console/console_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  std::string device;
  std::string hand;
  bool display = false;
  return runtime::service_main<haptic_console::Config>(
      argc, argv, "haptic_console", &haptic_console::describe,
      [&](runtime::Context& ctx, const haptic_console::Config& cfg) {
        haptic_console::Config c = cfg;
        if (!device.empty()) c.device = device;
        if (!hand.empty()) c.hand = hand;
        if (display) c.display = true;
        return haptic_console::run(ctx, c);
      },
      [&](CLI::App& app) {
        app.add_option("--device", device,
                       "input device: sim (simulated stick and operator) or sdl (joystick)")
            ->check(CLI::IsMember({"sim", "sdl"}));
        app.add_option("--hand", hand, "sim device: operator (simulated hand) or none (no hand on the stick)")
            ->check(CLI::IsMember({"operator", "none"}));
        app.add_flag("--display", display, "open the operator display window");
      });
}
