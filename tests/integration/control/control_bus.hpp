// The test side of the control node's bus: scripted publishers of operator/input,
// vision/path, vehicle/state and mission/path, and recorders of control/command,
// control/guidance and control/status, all in the test process over real DDS. A feeder
// thread republishes the current inputs at their nominal rates; a watcher thread keeps
// every output sample with the time it was taken (steady clock, the node's
// CLOCK_MONOTONIC). Thread-safe: tests call it from their own thread.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

namespace cohelm::testing {

using OperatorMsg = cohelm_input_OperatorInput;
using PathMsg = cohelm_perception_PathObservation;
using CommandMsg = cohelm_control_VelocityCommand;
using GuidanceMsg = cohelm_control_HapticGuidance;
using StatusMsg = cohelm_control_ControlStatus;

/// Seconds on the steady clock (CLOCK_MONOTONIC).
double now_s();

template <class T>
struct Stamped {
  double t_s{0.0};  ///< when the test took it, steady clock, s
  T msg{};
};

/// An operator sample: speed V, lateral stick phi, device ok, no mode request.
OperatorMsg operator_input(double speed_m_s, double phi_y_rad,
                           cohelm_input_ModeRequest req = cohelm_input_MODE_REQUEST_NONE);
/// A path observation; invalid ones carry status OBS_NO_PATH.
PathMsg path_observation(bool valid, double e2_m = 0.0, double e3_rad = 0.0, double rho_1_m = 0.0);

/// Starts the control binary on its compiled defaults (an empty --config) with "--set k=v"
/// for each entry, and waits for its ready line.
std::unique_ptr<Process> start_control(const std::vector<std::string>& sets);

class ControlBus {
 public:
  ControlBus();
  ~ControlBus();
  ControlBus(const ControlBus&) = delete;
  ControlBus& operator=(const ControlBus&) = delete;

  /// What the feeder publishes: operator input at 100 Hz, the path at 30 Hz, vehicle
  /// state at 50 Hz; an empty one is not published.
  void feed_operator(std::optional<OperatorMsg> m);
  void feed_path(std::optional<PathMsg> m);
  void feed_vehicle(bool on);
  /// Steady time of the last operator sample / path observation written, s.
  double last_operator_write_s();
  double last_path_write_s();

  /// Write one sample now, stamped now (outside the feeder: stop its feed of that topic
  /// first, or the feeder's next sample replaces this one in the node's keep-last-1
  /// reader). False when DDS refused it.
  bool write_operator(OperatorMsg m);
  bool write_path(PathMsg m);
  bool write_vehicle(cohelm_vehicle_VehicleState m);
  /// A plausible vehicle state (every field finite).
  static cohelm_vehicle_VehicleState vehicle_state();

  std::vector<Stamped<CommandMsg>> commands_since(double t_s);
  std::vector<Stamped<StatusMsg>> statuses_since(double t_s);
  std::optional<Stamped<CommandMsg>> last_command();
  std::optional<Stamped<StatusMsg>> last_status();
  std::optional<Stamped<GuidanceMsg>> last_guidance();

  /// Waits until pred(last command, last status, last guidance), all received after t_s,
  /// holds; true when it did within the timeout.
  bool wait_until(const std::function<bool(const CommandMsg&, const StatusMsg&, const GuidanceMsg&)>& pred,
                  double timeout_s, double after_s = 0.0);

 private:
  void feeder_loop();
  void watcher_loop();

  dds::Participant pp_;
  dds::QosConfig qos_;
  dds::Writer<OperatorMsg> op_w_;
  dds::Writer<PathMsg> path_w_;
  dds::Writer<cohelm_vehicle_VehicleState> vehicle_w_;
  dds::Reader<CommandMsg> cmd_r_;
  dds::Reader<GuidanceMsg> guidance_r_;
  dds::Reader<StatusMsg> status_r_;

  std::mutex m_;
  std::optional<OperatorMsg> op_;
  std::optional<PathMsg> path_;
  bool vehicle_{false};
  double last_op_write_s_{0.0};
  double last_path_write_s_{0.0};
  uint32_t op_seq_{0};
  std::vector<Stamped<CommandMsg>> cmds_;
  std::vector<Stamped<StatusMsg>> statuses_;
  std::vector<Stamped<GuidanceMsg>> guidance_;

  std::atomic<bool> stop_{false};
  std::thread feeder_;
  std::thread watcher_;
};

}  // namespace cohelm::testing
