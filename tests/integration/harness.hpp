// Integration-test harness: starts real binaries, prefixes and keeps their output, waits
// for a line (e.g. the service's "ready") with a timeout, and stops them with SIGTERM
// then SIGKILL. One Process per child; not thread-safe except where stated.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace cohelm::testing {

/// build/bin (from $COHELM_BIN_DIR, set by CTest).
std::string bin_dir();
/// The repository root (from $COHELM_SOURCE_DIR).
std::string source_dir();
/// Path of a project binary in build/bin.
std::string bin(const std::string& name);

class Process {
 public:
  /// Starts argv[0] with the given arguments; stdout and stderr are captured together,
  /// echoed to this process's stderr prefixed by "[label] ". extra_env adds KEY=VALUE.
  Process(std::string label, std::vector<std::string> argv, std::vector<std::string> extra_env = {});
  ~Process();  // stops the process (SIGTERM, then SIGKILL after 3 s)
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  /// Waits until a line matching `pattern` has been printed (lines printed earlier count).
  bool wait_for(const std::string& pattern, std::chrono::milliseconds timeout);
  /// Waits for the service's "ready" line.
  bool wait_ready(std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
    return wait_for("\\] ready", timeout);
  }
  /// Sends a signal.
  void signal(int sig);
  /// SIGTERM, wait up to grace, then SIGKILL. Returns the exit status (128+N for signal N).
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(3));
  /// Waits for the process to end by itself; nullopt on timeout. Once it ended, output()
  /// has all it printed (waits up to 2 s more for its pipe to close).
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  bool running();
  pid_t pid() const { return pid_; }
  /// Everything printed so far. Thread-safe.
  std::string output();
  std::vector<std::string> lines();
  /// How many lines printed so far match `pattern`. Thread-safe.
  int count(const std::string& pattern);

 private:
  void reader_loop();
  bool reap(bool block);

  std::string label_;
  pid_t pid_{-1};
  int fd_{-1};
  std::optional<int> status_;
  std::thread reader_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::string> lines_;
  bool eof_{false};
};

/// Runs a command to completion (bounded by timeout, then killed) and returns
/// {exit status, output}.
std::pair<int, std::string> run(const std::string& label, std::vector<std::string> argv,
                                std::chrono::milliseconds timeout = std::chrono::seconds(30),
                                std::vector<std::string> extra_env = {});

}  // namespace cohelm::testing
