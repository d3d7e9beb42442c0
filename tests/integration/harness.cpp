#include "tests/integration/harness.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

extern char** environ;

namespace cohelm::testing {

std::string bin_dir() {
  const char* d = std::getenv("COHELM_BIN_DIR");
  if (d == nullptr) throw std::runtime_error("COHELM_BIN_DIR is not set (run the test through ctest)");
  return d;
}

std::string source_dir() {
  const char* d = std::getenv("COHELM_SOURCE_DIR");
  if (d == nullptr) throw std::runtime_error("COHELM_SOURCE_DIR is not set (run the test through ctest)");
  return d;
}

std::string bin(const std::string& name) { return bin_dir() + "/" + name; }

Process::Process(std::string label, std::vector<std::string> argv, std::vector<std::string> extra_env)
    : label_(std::move(label)) {
  int p[2];
  if (pipe2(p, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  for (auto& x : extra_env) env.push_back(x);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Child: own process group so that a stop reaches its children too.
    setpgid(0, 0);
    dup2(p[1], 1);
    dup2(p[1], 2);
    std::vector<char*> av;
    for (auto& a : argv) av.push_back(a.data());
    av.push_back(nullptr);
    std::vector<char*> ev;
    for (auto& x : env) ev.push_back(x.data());
    ev.push_back(nullptr);
    execve(av[0], av.data(), ev.data());
    std::fprintf(stderr, "exec %s failed: %s\n", av[0], std::strerror(errno));
    _exit(127);
  }
  close(p[1]);
  fd_ = p[0];
  reader_ = std::thread([this] { reader_loop(); });
}

Process::~Process() {
  if (running()) stop();
  if (reader_.joinable()) reader_.join();
  if (fd_ >= 0) close(fd_);
}

void Process::reader_loop() {
  std::string buf;
  char chunk[4096];
  for (;;) {
    const ssize_t n = read(fd_, chunk, sizeof chunk);
    if (n <= 0) break;
    buf.append(chunk, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = buf.find('\n')) != std::string::npos) {
      std::string line = buf.substr(0, nl);
      buf.erase(0, nl + 1);
      std::cerr << "[" << label_ << "] " << line << '\n';
      std::lock_guard<std::mutex> lk(m_);
      lines_.push_back(std::move(line));
      cv_.notify_all();
    }
  }
  std::lock_guard<std::mutex> lk(m_);
  if (!buf.empty()) lines_.push_back(buf);
  eof_ = true;
  cv_.notify_all();
}

int Process::count(const std::string& pattern) {
  const std::regex re(pattern);
  int n = 0;
  for (const std::string& l : lines())
    if (std::regex_search(l, re)) ++n;
  return n;
}

bool Process::wait_for(const std::string& pattern, std::chrono::milliseconds timeout) {
  const std::regex re(pattern);
  std::unique_lock<std::mutex> lk(m_);
  std::size_t checked = 0;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    for (; checked < lines_.size(); ++checked) {
      if (std::regex_search(lines_[checked], re)) return true;
    }
    if (eof_) return false;
    if (cv_.wait_until(lk, deadline) == std::cv_status::timeout) {
      for (; checked < lines_.size(); ++checked)
        if (std::regex_search(lines_[checked], re)) return true;
      return false;
    }
  }
}

void Process::signal(int sig) {
  if (pid_ > 0 && !status_) kill(pid_, sig);
}

bool Process::reap(bool block) {
  if (status_) return true;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, block ? 0 : WNOHANG);
  if (r == pid_) {
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return true;
  }
  return false;
}

bool Process::running() { return pid_ > 0 && !reap(false); }

std::optional<int> Process::wait_exit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!reap(false)) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Its last lines may still be in the pipe or in reader_loop (a test read an empty output()
  // right after an exit whose line had been echoed): wait for the end of the pipe, bounded,
  // since a child it left behind may hold the pipe open.
  std::unique_lock<std::mutex> lk(m_);
  cv_.wait_for(lk, std::chrono::seconds(2), [this] { return eof_; });
  return status_;
}

int Process::stop(std::chrono::milliseconds grace) {
  if (!reap(false)) {
    kill(pid_, SIGTERM);
    if (!wait_exit(grace)) {
      std::cerr << "[" << label_ << "] did not stop within " << grace.count() << " ms: SIGKILL\n";
      kill(-pid_, SIGKILL);
      kill(pid_, SIGKILL);
      reap(true);
    }
  }
  if (reader_.joinable()) reader_.join();
  return *status_;
}

std::string Process::output() {
  std::lock_guard<std::mutex> lk(m_);
  std::string s;
  for (const auto& l : lines_) s += l + "\n";
  return s;
}

std::vector<std::string> Process::lines() {
  std::lock_guard<std::mutex> lk(m_);
  return lines_;
}

std::pair<int, std::string> run(const std::string& label, std::vector<std::string> argv,
                                std::chrono::milliseconds timeout, std::vector<std::string> extra_env) {
  Process p(label, std::move(argv), std::move(extra_env));
  p.wait_exit(timeout);
  const int rc = p.stop();  // the status when it ended by itself; kills it on timeout
  return {rc, p.output()};
}

}  // namespace cohelm::testing
