#include <ctime>

#include "common/dds/typed.hpp"

namespace cohelm::dds {

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace cohelm::dds
