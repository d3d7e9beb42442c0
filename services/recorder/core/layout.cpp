#include "services/recorder/core/layout.hpp"

#include <cstdio>
#include <ctime>

namespace cohelm::recorder {

std::string csv_name(const std::string& topic) {
  std::string s = topic;
  for (char& c : s) {
    if (c == '/') c = '_';
  }
  return s + ".csv";
}

std::string frame_name(uint32_t seq, bool jpeg) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "camera_image/%06u.%s", seq, jpeg ? "jpg" : "raw");
  return buf;
}

bool FlushClock::due(double now_s) {
  if (last_s_ < 0.0 || now_s - last_s_ >= period_s_) {
    last_s_ = now_s;
    return true;
  }
  return false;
}

std::string stamp_dir_name(int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

}  // namespace cohelm::recorder
