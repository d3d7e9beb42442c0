// vehicle_io: the vehicle on the bus (backend `sim` by default). See vehicle_io_node.hpp.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <string>

#include "services/vehicle_io/vehicle_io_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  // runtime::service_main wakes its signal thread with SIGUSR2 when the service returns,
  // but that thread blocks SIGUSR2 only once it runs: a service that returns at once (a
  // rejected key) could be killed by its own wake-up (exit 140). Blocking it here first,
  // so every thread inherits the mask, closes that window; sigwait still receives it.
  sigset_t usr2;
  sigemptyset(&usr2);
  sigaddset(&usr2, SIGUSR2);
  pthread_sigmask(SIG_BLOCK, &usr2, nullptr);

  vehicle_io::Options o;
  return runtime::service_main<vehicle_io::Config>(
      argc, argv, "vehicle_io", &vehicle_io::describe,
      [&](runtime::Context& ctx, const vehicle_io::Config& cfg) { return vehicle_io::run(ctx, cfg, o); },
      [&](CLI::App& app) {
        app.add_option("--backend", o.backend,
                       "the vehicle: sim (simulator, default) or mavlink (ArduSub, not built yet)")
            ->check([](const std::string& v) -> std::string {
              if (v == "sim") return {};
              if (v == "mavlink")
                return "mavlink: not built yet (the ArduSub backend comes with a later issue)";
              return v + ": unknown backend (sim, mavlink)";
            });
        app.add_option("--rate-factor", o.rate_factor,
                       "simulated seconds per wall-clock second (overrides sim.rate_factor)")
            ->check(CLI::Range(0.05, 20.0));
      });
}
