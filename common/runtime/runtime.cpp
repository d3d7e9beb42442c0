#include "common/runtime/runtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <thread>

namespace cohelm::runtime {

Context::Context(std::string name, dds_domainid_t domain, std::shared_ptr<spdlog::logger> log,
                 const dds::SecurityOptions& security)
    : name_(std::move(name)), log_(std::move(log)), pp_(domain, security, "cohelm/" + name_), stop_gc_(pp_) {}

void Context::request_stop() {
  stop_.store(true, std::memory_order_release);
  stop_gc_.trigger();
}

void Context::ready() {
  if (ready_logged_) return;
  ready_logged_ = true;
  const std::string sec =
      pp_.security().enabled() ? " secured as " + pp_.security().role + " from " + pp_.security().dir : "";
  if (pp_.domain() == DDS_DOMAIN_DEFAULT) {
    log_->info("ready (default domain){}", sec);
  } else {
    log_->info("ready (domain {}){}", pp_.domain(), sec);
  }
  log_->flush();
}

std::string default_config_path(const std::string& service) {
  namespace fs = std::filesystem;
  const std::string file = service + ".yaml";
  std::vector<fs::path> dirs;
  if (const char* d = std::getenv("COHELM_CONFIG_DIR")) dirs.emplace_back(d);
  if (const char* d = std::getenv("COHELM_SOURCE_DIR")) dirs.emplace_back(fs::path(d) / "deploy" / "config");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path() / ".." / ".." / "deploy" / "config");
  for (const fs::path& d : dirs) {
    if (fs::exists(d / file, ec)) return (d / file).lexically_normal().string();
  }
  return {};
}

namespace detail {

int run_common(int argc, char** argv, const std::string& name, const ExtraOptions& extra,
               const std::function<config::Binder*(void)>& binder_for_print,
               const std::function<void(const CommonOptions&)>& load,
               const std::function<int(Context&)>& body) {
  CLI::App app{"cohelm " + name};
  CommonOptions o;
  app.add_option("--config", o.config_path, "YAML config file (default: deploy/config/" + name + ".yaml)");
  app.add_option("--set", o.sets, "override one key: --set key=value (repeatable)");
  app.add_option("--domain", o.domain, "DDS domain id (default: $COHELM_DOMAIN, else Cyclone's default)");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--security", o.security_dir,
                 "DDS Security directory made by `cohelm security init` (default: $COHELM_SECURITY_DIR)");
  app.add_flag("--print-config", o.print_config,
               "print every config key with default, range and unit, then exit");
  if (extra) extra(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : config::kExitConfigError;
  }
  if (o.print_config) {
    std::cout << config::documented_yaml(*binder_for_print(), name + " configuration");
    return 0;
  }

  auto log = spdlog::stdout_color_mt(name);
  log->set_pattern("%H:%M:%S.%e [%n] [%^%l%$] %v");
  log->set_level(spdlog::level::from_str(o.log_level));
  log->flush_on(spdlog::level::info);

  if (o.config_path.empty()) o.config_path = default_config_path(name);
  try {
    load(o);
  } catch (const config::ConfigError& e) {
    log->error("configuration rejected: {}", e.what());
    std::cerr << name << ": configuration rejected: " << e.what() << std::endl;
    return config::kExitConfigError;
  }
  if (!o.config_path.empty()) log->info("config {}", o.config_path);

  // Block the stop signals in every thread (DDS starts its own) and take them on one thread
  // with sigwait, so that shutdown can call into DDS safely.
  // SIGUSR2 is the private wake-up used when the body returns on its own; it must be
  // blocked before the signal thread exists, or a body that returns at once (a rejected
  // key) could kill the process with it.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);

  std::unique_ptr<Context> ctx;
  try {
    ctx = std::make_unique<Context>(name, dds::resolve_domain(o.domain), log,
                                    dds::resolve_security(o.security_dir, name));
  } catch (const dds::SecurityError& e) {
    log->error("security set-up rejected: {}", e.what());
    std::cerr << name << ": security set-up rejected: " << e.what() << std::endl;
    return config::kExitConfigError;
  } catch (const std::exception& e) {
    log->critical("set-up failed: {}", e.what());
    return 1;
  }

  std::atomic<bool> done{false};
  std::thread sig([&] {
    int s = 0;
    sigwait(&set, &s);
    if (!done.load()) {
      log->info("{} received, stopping", s == SIGINT ? "SIGINT" : (s == SIGTERM ? "SIGTERM" : "stop"));
      ctx->request_stop();
    }
  });

  int rc = 0;
  try {
    rc = body(*ctx);
  } catch (const config::ConfigError& e) {
    log->error("configuration rejected: {}", e.what());
    rc = config::kExitConfigError;
  } catch (const dds::SecurityError& e) {
    log->error("security set-up rejected: {}", e.what());
    rc = config::kExitConfigError;
  } catch (const std::exception& e) {
    log->critical("stopped by an error: {}", e.what());
    rc = 1;
  }
  done.store(true);
  pthread_kill(sig.native_handle(), SIGUSR2);
  sig.join();
  log->info("stopped (exit {})", rc);
  log->flush();
  ctx.reset();
  spdlog::drop(name);
  return rc;
}

}  // namespace detail
}  // namespace cohelm::runtime
