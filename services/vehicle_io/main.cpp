// vehicle_io: the vehicle on the bus (backend `sim` by default). See vehicle_io_node.hpp.
#include <CLI/CLI.hpp>
#include <string>

#include "services/vehicle_io/vehicle_io_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  vehicle_io::Options o;
  return runtime::service_main<vehicle_io::Config>(
      argc, argv, "vehicle_io", &vehicle_io::describe,
      [&](runtime::Context& ctx, const vehicle_io::Config& cfg) { return vehicle_io::run(ctx, cfg, o); },
      [&](CLI::App& app) {
        app.add_option(
               "--backend", o.backend,
               "the vehicle: sim (simulator, default) or mavlink (ArduSub over MAVLink/UDP, mavlink.* keys)")
            ->check([](const std::string& v) -> std::string {
              if (v == "sim" || v == "mavlink") return {};
              return v + ": unknown backend (sim, mavlink)";
            });
        app.add_option("--rate-factor", o.rate_factor,
                       "simulated seconds per wall-clock second (overrides sim.rate_factor)")
            ->check(CLI::Range(0.05, 20.0));
      });
}
