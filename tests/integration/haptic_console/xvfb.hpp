// An X server of the test's own (Xvfb on a free display number) and screenshots of it with
// ImageMagick's `import`, for the display tests.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/integration/haptic_console/console_bus.hpp"
#include "tests/integration/harness.hpp"

namespace cohelm::testing {

inline bool path_exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

// The harness execs without a PATH search: find the tool.
inline std::string which(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t i = 0;
  while (i <= dirs.size()) {
    const std::size_t j = std::min(dirs.find(':', i), dirs.size());
    const std::string cand = dirs.substr(i, j - i) + "/" + name;
    if (::access(cand.c_str(), X_OK) == 0) return cand;
    i = j + 1;
  }
  return name;
}

// The socket and lock file of X display n (snprintf: GCC 12 warns falsely on string + here).
inline std::string x_socket(int n) {
  char b[64];
  std::snprintf(b, sizeof b, "/tmp/.X11-unix/X%d", n);
  return b;
}
inline std::string x_lock(int n) {
  char b[64];
  std::snprintf(b, sizeof b, "/tmp/.X%d-lock", n);
  return b;
}

// The pid in X display n's lock file (the server that holds it), -1 when there is none.
inline long x_lock_pid(int n) {
  std::FILE* f = std::fopen(x_lock(n).c_str(), "r");
  if (f == nullptr) return -1;
  long pid = -1;
  if (std::fscanf(f, "%ld", &pid) != 1) pid = -1;
  std::fclose(f);
  return pid;
}

// An X server on a free display number of its own. -noreset: by default the server resets
// when its last client disconnects, and a client that connects meanwhile is dropped
// (XOpenDisplay fails; xorg/xserver issue 1102): a CI run saw openbox fail to open the
// display while the test polled it with xprop. The lock file's pid makes the display ours:
// two tests that pick the same free number at once do not both believe they own it.
struct Xvfb {
  std::unique_ptr<Process> proc;
  std::string display;
  explicit Xvfb(const std::string& screen = "1024x768x24") {
    for (int n = 140 + static_cast<int>(getpid() % 40); n < 240 && !proc; ++n) {
      if (path_exists(x_socket(n)) || path_exists(x_lock(n))) continue;
      char d[16];
      std::snprintf(d, sizeof d, ":%d", n);
      auto p = std::make_unique<Process>(
          "Xvfb",
          std::vector<std::string>{which("Xvfb"), d, "-screen", "0", screen, "-nolisten", "tcp", "-noreset"});
      for (int i = 0; i < 100 && p->running() && !path_exists(x_socket(n)); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (p->running() && path_exists(x_socket(n)) && x_lock_pid(n) == static_cast<long>(p->pid())) {
        proc = std::move(p);
        display = d;
      }
    }
  }
};

/// A screenshot of the whole X screen (empty on failure, with `why`). With
/// COHELM_KEEP_SCREENSHOT set the PNG stays in the temp directory, named after `tag`.
inline cv::Mat screenshot(const Xvfb& x, const std::string& tag, std::string* why) {
  const std::string shot =
      (std::filesystem::temp_directory_path() / ("cohelm_" + tag + "_" + std::to_string(getpid()) + ".png"))
          .string();
  const auto [rc, out] = run("import", {which("import"), "-window", "root", shot}, std::chrono::seconds(20),
                             {"DISPLAY=" + x.display});
  if (rc != 0) {
    if (why != nullptr) *why = out;
    return {};
  }
  cv::Mat screen = cv::imread(shot, cv::IMREAD_COLOR);
  if (std::getenv("COHELM_KEEP_SCREENSHOT") == nullptr) std::filesystem::remove(shot);
  return screen;
}

/// The console (no hand on the stick) with its window on x at 15 Hz, once the window is up;
/// null when it did not come up within 5 s.
inline std::unique_ptr<Process> start_window_console(const Xvfb& x) {
  auto console =
      start_console({"--hand", "none", "--display", "--set", "display.rate_hz=15"}, {"DISPLAY=" + x.display});
  if (console && !console->wait_for("display window", std::chrono::seconds(5))) console.reset();
  return console;
}

/// img as a JPEG (quality 92) into `jpeg`; returns the decoded picture (what the console shows).
inline cv::Mat jpeg_of(const cv::Mat& img, std::vector<std::uint8_t>& jpeg) {
  cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 92});
  return cv::imdecode(jpeg, cv::IMREAD_COLOR);
}

/// A region of a 640 x 480 camera image that neither the HUD's boxes (hud_layout at scale 1)
/// nor the display tests' path overlay (right of u = 300) cover.
inline const cv::Rect kHudFreePatch{200, 100, 90, 300};

/// Where `image` (the camera picture as sent) is on the screen: the offset at which its
/// `patch` matches best (TM_CCOEFF_NORMED score in *best).
inline cv::Point locate_image(const cv::Mat& screen, const cv::Mat& image, const cv::Rect& patch,
                              double* best) {
  cv::Mat score;
  cv::matchTemplate(screen, image(patch), score, cv::TM_CCOEFF_NORMED);
  cv::Point at;
  cv::minMaxLoc(score, nullptr, best, nullptr, &at);
  return {at.x - patch.x, at.y - patch.y};
}

}  // namespace cohelm::testing
