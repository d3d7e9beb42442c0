#include "tests/integration/vision/vision_it.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <sstream>

namespace cohelm::vision_it {

double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

PathRecorder::PathRecorder(const dds::Participant& pp)
    // Listener QoS keeping 256 samples: nothing is lost between two takes of this thread.
    : reader_(pp, std::string(dds::topics::kVisionPath), dds::Profile::Command, dds::QosConfig{}, true, 256),
      thread_([this] { loop(); }) {}

PathRecorder::~PathRecorder() {
  stop_.store(true);
  thread_.join();
}

bool PathRecorder::wait_matched(double timeout_s) {
  const double end = mono_s() + timeout_s;
  while (mono_s() < end) {
    if (reader_.poll_events().matched_current > 0) return true;
    sleep_s(0.01);
  }
  return false;
}

void PathRecorder::loop() {
  while (!stop_.load()) {
    if (!reader_.wait(std::chrono::milliseconds(20))) continue;
    const double t = mono_s();
    std::vector<Obs> got;
    reader_.take_each([&](const PathMsg& m, const dds_sample_info_t&) {
      Obs o;
      o.recv_s = t;
      o.stamp_ns = m.stamp_ns;
      o.frame_stamp_ns = m.frame_stamp_ns;
      o.frame_seq = m.frame_seq;
      o.valid = m.valid;
      o.status = m.status;
      o.e2_m = m.e2_m;
      o.e3_rad = m.e3_rad;
      o.rho_1_m = m.rho_1_m;
      o.rho_from_tag = m.rho_from_tag;
      o.confidence = m.confidence;
      o.last_tag_id = m.last_tag_id;
      o.tag_ids.assign(m.tag_ids._buffer, m.tag_ids._buffer + m.tag_ids._length);
      o.latency_ms = m.latency_ms;
      got.push_back(std::move(o));
    });
    {
      std::lock_guard<std::mutex> l(m_);
      all_.insert(all_.end(), got.begin(), got.end());
    }
    cv_.notify_all();
  }
}

std::optional<Obs> PathRecorder::wait_seq(std::uint32_t seq, double timeout_s) {
  std::unique_lock<std::mutex> l(m_);
  std::optional<Obs> found;
  cv_.wait_for(l, std::chrono::duration<double>(timeout_s), [&] {
    for (auto it = all_.rbegin(); it != all_.rend(); ++it) {
      if (it->frame_seq == seq) {
        found = *it;
        return true;
      }
    }
    return false;
  });
  return found;
}

std::vector<Obs> PathRecorder::all() {
  std::lock_guard<std::mutex> l(m_);
  return all_;
}

std::vector<Obs> PathRecorder::since(double t_s) {
  std::lock_guard<std::mutex> l(m_);
  std::vector<Obs> out;
  for (const Obs& o : all_)
    if (o.recv_s >= t_s) out.push_back(o);
  return out;
}

const scenario::Scenario& u_path() {
  static const scenario::Scenario sc = scenario::load_scenario(scenario::find_scenario("u_path"));
  return sc;
}

cohelm_mission_PathMap path_map(const scenario::Scenario& sc, MissionStorage& storage,
                                std::int64_t stamp_ns) {
  cohelm_mission_PathMap m{};
  m.stamp_ns = stamp_ns;
  std::snprintf(m.name, sizeof m.name, "%s", sc.name.c_str());
  std::snprintf(m.tag_family, sizeof m.tag_family, "%s", sc.tag_family.c_str());
  m.pool_x_m = sc.pool_x_m;
  m.pool_y_m = sc.pool_y_m;
  m.start_x_m = sc.path_start.x;
  m.start_y_m = sc.path_start.y;
  m.start_theta_rad = sc.path_start.theta;
  m.tape_width_m = sc.tape_width_m;
  m.goal_s_m = sc.goal_s_m;
  storage.segments.clear();
  for (const geometry::SegmentSpec& s : sc.segments)
    storage.segments.push_back({s.length_m, s.curvature_1_m});
  storage.tags.clear();
  for (const scenario::Tag& t : sc.tags)
    storage.tags.push_back({t.id, t.s_m, t.center.x, t.center.y, t.yaw_rad, t.size_m, t.curvature_after_1_m});
  m.segments._buffer = storage.segments.data();
  m.segments._length = m.segments._maximum = static_cast<std::uint32_t>(storage.segments.size());
  m.tags._buffer = storage.tags.data();
  m.tags._length = m.tags._maximum = static_cast<std::uint32_t>(storage.tags.size());
  return m;
}

geometry::Pose2 pose_for(const geometry::Path& path, double s, double e2, double e3, geometry::Vec2 offset) {
  const geometry::Pose2 p = path.pose_at(s);
  const double theta = p.theta - e3;
  // world_to_body(reference, path point) = (0, e2): the path point lies e2 to the left.
  const geometry::Vec2 ref = p.position() - geometry::rotate({0.0, e2}, theta);
  const geometry::Vec2 origin = ref - geometry::rotate(offset, theta);
  return {origin.x, origin.y, theta};
}

geometry::Pose2 reference_pose(const geometry::Pose2& q, geometry::Vec2 offset) {
  const geometry::Vec2 r = geometry::body_to_world(q, offset);
  return {r.x, r.y, q.theta};
}

double edge_distance(const scenario::Scenario& sc, double s) {
  double d = std::min(s, sc.path.length() - s);
  for (const scenario::Gap& g : sc.gaps)
    d = std::min({d, std::abs(s - g.s_start_m), std::abs(s - g.s_end_m)});
  return d;
}

std::unique_ptr<testing::Process> start_vision(const std::vector<std::string>& sets) {
  std::vector<std::string> argv{testing::bin("vision"), "--set", "vision.stats_period_s=0"};
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  auto p = std::make_unique<testing::Process>("vision", argv);
  EXPECT_TRUE(p->wait_ready(std::chrono::seconds(20))) << "vision did not get ready";
  return p;
}

std::optional<Totals> totals_of(const std::string& output) {
  static const std::regex re(
      R"(totals: frames (\d+) processed, (\d+) skipped or lost, (\d+) bad, (\d+) errors; observations (\d+) valid, (\d+) invalid; camera distance unknown on (\d+))");
  std::smatch m;
  if (!std::regex_search(output, m, re)) return std::nullopt;
  auto n = [&](std::size_t i) { return static_cast<std::uint64_t>(std::stoull(m[i].str())); };
  return Totals{n(1), n(2), n(3), n(4), n(5), n(6), n(7)};
}

std::size_t count_lines(const std::string& output, const std::string& needle) {
  std::istringstream in(output);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += line.find(needle) != std::string::npos ? 1u : 0u;
  return n;
}

double rms(const std::vector<double>& v) {
  double ss = 0.0;
  for (double x : v) ss += x * x;
  return v.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(v.size()));
}

}  // namespace cohelm::vision_it
