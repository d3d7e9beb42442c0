// The on-disk layout of a trial log, and the pure rules the recorder follows.
//   <dir>/meta.json                 scenario, configs, seed, version, per-topic counts
//   <dir>/<topic with / as _>.csv   one row per sample: recv_ns, then every field
//   <dir>/camera_image/<seq>.jpg    frame bytes (the csv's data cell holds the file name)
//   <dir>/recording.mcap            every sample as received (CDR), schemas = the IDL
#pragma once

#include <cstdint>
#include <string>

namespace cohelm::recorder {

/// The MCAP file of a recording (beside the CSVs), see mcap_writer.hpp.
inline constexpr const char* kMcapName = "recording.mcap";

/// "camera/image" -> "camera_image.csv".
std::string csv_name(const std::string& topic);
/// The frame file of a camera sample: "camera_image/000123.jpg" (".raw" for raw encodings).
std::string frame_name(uint32_t seq, bool jpeg);

/// When to flush: at least every period_s, so a crash loses at most that much.
class FlushClock {
 public:
  explicit FlushClock(double period_s) : period_s_(period_s) {}
  /// True when a flush is due at time now_s (monotonic seconds); then restarts the period.
  bool due(double now_s);

 private:
  double period_s_;
  double last_s_{-1.0};
};

/// Keeps every n-th camera frame (n = 0 keeps none, 1 keeps all).
inline bool keep_frame(uint64_t index, int every_n) {
  return every_n > 0 && index % static_cast<uint64_t>(every_n) == 0;
}

/// A directory name for a recording started at wall time unix_s: "20261211-234501".
std::string stamp_dir_name(int64_t unix_s);

}  // namespace cohelm::recorder
