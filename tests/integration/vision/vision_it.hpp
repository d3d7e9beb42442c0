// Test side of the vision node's bus, shared by the vision integration tests: a recorder
// of vision/path (deep copies, with receive times), a sampler of any flat topic (sim/truth),
// the u_path scenario as a PathMap, vehicle poses placed at a wanted (e2, e3), and the
// node's start and its shutdown totals. Test code; thread-safe where stated.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "common/geometry/path.hpp"
#include "common/scenario/scenario.hpp"
#include "tests/integration/harness.hpp"

namespace cohelm::vision_it {

using PathMsg = cohelm_perception_PathObservation;

/// Seconds on the steady clock.
double mono_s();
void sleep_s(double s);

/// One vision/path sample, copied out of DDS.
struct Obs {
  double recv_s{0.0};  ///< when the test took it, steady clock, s
  std::int64_t stamp_ns{0};
  std::int64_t frame_stamp_ns{0};
  std::uint32_t frame_seq{0};
  bool valid{false};
  cohelm_perception_ObservationStatus status{cohelm_perception_OBS_BAD_FRAME};
  double e2_m{0.0};
  double e3_rad{0.0};
  double rho_1_m{0.0};
  bool rho_from_tag{false};
  double confidence{0.0};
  std::int32_t last_tag_id{-1};
  std::vector<std::int32_t> tag_ids;
  double latency_ms{0.0};
};

/// Records every vision/path sample on its own thread. Thread-safe.
class PathRecorder {
 public:
  explicit PathRecorder(const dds::Participant& pp);
  ~PathRecorder();
  PathRecorder(const PathRecorder&) = delete;
  PathRecorder& operator=(const PathRecorder&) = delete;

  /// Waits until the vision writer is matched.
  bool wait_matched(double timeout_s);
  /// Waits for the observation of frame `seq` (received after any earlier call's).
  std::optional<Obs> wait_seq(std::uint32_t seq, double timeout_s);
  std::vector<Obs> all();
  std::vector<Obs> since(double t_s);

 private:
  void loop();
  dds::Reader<PathMsg> reader_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<Obs> all_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Keeps every sample of a flat topic (no sequences), e.g. sim/truth, with receive times.
template <class T>
class Sampler {
 public:
  Sampler(const dds::Participant& pp, std::string_view topic)
      : reader_(pp, std::string(topic), dds::topics::find(topic)->profile, dds::QosConfig{}, true, 512),
        thread_([this] { loop(); }) {}
  ~Sampler() {
    stop_.store(true);
    thread_.join();
  }
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  std::vector<T> all() {
    std::lock_guard<std::mutex> l(m_);
    return all_;
  }

 private:
  void loop() {
    while (!stop_.load()) {
      if (!reader_.wait(std::chrono::milliseconds(20))) continue;
      std::lock_guard<std::mutex> l(m_);
      reader_.take_each([&](const T& s, const dds_sample_info_t&) { all_.push_back(s); });
    }
  }
  dds::Reader<T> reader_;
  std::mutex m_;
  std::vector<T> all_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// deploy/scenarios/u_path.yaml.
const scenario::Scenario& u_path();

/// The scenario as vehicle_io latches it on mission/path. The sample borrows `storage`
/// (segments and tags); both must live while the sample is used.
struct MissionStorage {
  std::vector<cohelm_mission_Segment> segments;
  std::vector<cohelm_mission_Tag> tags;
};
cohelm_mission_PathMap path_map(const scenario::Scenario& sc, MissionStorage& storage, std::int64_t stamp_ns);

/// Vehicle pose whose reference point (the surface point above the optical centre at
/// `offset`, body frame) is e2 to the right of the path point at arc length s along the
/// vehicle's lateral axis, heading theta_r(s) - e3. Its pose is reference_pose().
geometry::Pose2 pose_for(const geometry::Path& path, double s, double e2, double e3, geometry::Vec2 offset);
geometry::Pose2 reference_pose(const geometry::Pose2& q, geometry::Vec2 offset);

/// Arc-length distance from s to the nearest gap edge or path end.
double edge_distance(const scenario::Scenario& sc, double s);

/// Starts `vision` on the deploy config with "--set k=v" for each entry and waits for ready.
std::unique_ptr<testing::Process> start_vision(const std::vector<std::string>& sets = {});

/// The counters of the node's shutdown line ("totals: frames ...").
struct Totals {
  std::uint64_t processed{0}, skipped{0}, bad{0}, errors{0}, valid{0}, invalid{0}, no_distance{0};
};
std::optional<Totals> totals_of(const std::string& output);
/// Lines of `output` containing `needle`.
std::size_t count_lines(const std::string& output, const std::string& needle);

/// Root mean square of v (0 for none).
double rms(const std::vector<double>& v);

}  // namespace cohelm::vision_it
