// CLOCK_MONOTONIC in seconds for the node's threads (the same clock as runtime::mono_s(),
// without linking the runtime into the device and display libraries). Thread-safe.
#pragma once

#include <ctime>

namespace cohelm::haptic_console {

inline double mono_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace cohelm::haptic_console
