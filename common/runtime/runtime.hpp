// The service `main` helper: command line (CLI11: --config, --set, --domain,
// --log-level, --print-config), logging (spdlog, named after the service), clean shutdown
// on SIGINT/SIGTERM (exit 0), the DDS participant and a guard condition that wakes the
// service's waitsets on shutdown, and the one `ready` log line the integration harness
// waits for. Exit status: 0 clean stop, 2 rejected configuration or security set-up (a
// security file that cannot be loaded, a topic the permissions forbid), 1 any other error.
// With --security DIR (or $COHELM_SECURITY_DIR) the participant runs DDS Security with the
// service's role (its name, or $COHELM_SECURITY_ROLE) from DIR.
#pragma once

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/waitset.hpp"
#include "common/runtime/loop_timing.hpp"

namespace cohelm::runtime {

/// What a running service gets. Owned by service_main; valid for the run callback's duration.
class Context {
 public:
  Context(std::string name, dds_domainid_t domain, std::shared_ptr<spdlog::logger> log,
          const dds::SecurityOptions& security = {});

  const std::string& name() const { return name_; }
  spdlog::logger& log() { return *log_; }
  std::shared_ptr<spdlog::logger> logger() { return log_; }
  const dds::Participant& participant() const { return pp_; }
  dds_domainid_t domain() const { return pp_.domain(); }

  /// True once SIGINT/SIGTERM arrived (or request_stop was called). Thread-safe.
  bool stopping() const { return stop_.load(std::memory_order_acquire); }
  void request_stop();
  /// Triggered on shutdown: attach it to every WaitSet the service blocks on.
  dds_entity_t stop_condition() const { return stop_gc_.handle(); }
  /// Logs the single "ready" line. Call once readers and writers exist.
  void ready();

 private:
  std::string name_;
  std::shared_ptr<spdlog::logger> log_;
  dds::Participant pp_;
  dds::GuardCondition stop_gc_;
  std::atomic<bool> stop_{false};
  bool ready_logged_{false};
};

/// A fixed-rate loop on CLOCK_MONOTONIC with absolute deadlines (no drift): a DeadlineLoop
/// (loop_timing.hpp) that stops with the service. Not thread-safe.
class RateLoop {
 public:
  explicit RateLoop(double rate_hz) : loop_(rate_hz) {}
  /// Marks the end of this cycle's work, sleeps until the next period and returns
  /// false when the service is stopping. After an overrun it re-phases rather than bursting.
  bool next(const Context& ctx) {
    loop_.done();
    loop_.wait();
    return !ctx.stopping();
  }
  double period_s() const { return loop_.period_s(); }
  const CycleStats& stats() const { return loop_.stats(); }
  CycleStats& stats() { return loop_.stats(); }

 private:
  DeadlineLoop loop_;
};

/// The options every service shares, parsed by service_main.
struct CommonOptions {
  std::string config_path;
  std::vector<std::string> sets;
  std::optional<int> domain;
  std::string log_level{"info"};
  bool print_config{false};
  std::optional<std::string> security_dir;  ///< --security (else $COHELM_SECURITY_DIR)
};

/// Locates deploy/config/<service>.yaml: $COHELM_CONFIG_DIR, $COHELM_SOURCE_DIR/deploy/config,
/// then relative to the executable (build/bin/../../deploy/config). Empty when not found.
std::string default_config_path(const std::string& service);

using ExtraOptions = std::function<void(CLI::App&)>;

/// Runs a service: parses the command line, loads and validates the Config (exit 2 with a
/// message naming the file and key on failure), sets up logging, signals and DDS, then
/// calls run(ctx, cfg). Returns the process exit status.
template <class Config>
int service_main(int argc, char** argv, const std::string& name, void (*describe)(config::Binder&, Config&),
                 const std::function<int(Context&, const Config&)>& run, const ExtraOptions& extra = {});

// Implementation details shared by all instantiations.
namespace detail {
int run_common(int argc, char** argv, const std::string& name, const ExtraOptions& extra,
               const std::function<config::Binder*(void)>& binder_for_print,
               const std::function<void(const CommonOptions&)>& load,
               const std::function<int(Context&)>& body);
}

template <class Config>
int service_main(int argc, char** argv, const std::string& name, void (*describe)(config::Binder&, Config&),
                 const std::function<int(Context&, const Config&)>& run, const ExtraOptions& extra) {
  Config cfg{};
  Config defaults{};
  config::Binder print_binder;
  return detail::run_common(
      argc, argv, name, extra,
      [&]() {
        describe(print_binder, defaults);
        return &print_binder;
      },
      [&](const CommonOptions& o) { cfg = config::load<Config>(o.config_path, o.sets, describe); },
      [&](Context& ctx) { return run(ctx, cfg); });
}

}  // namespace cohelm::runtime
