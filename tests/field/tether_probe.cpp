// tether_probe: what one side of the tether receives, for the field harness (tether.py).
// Subscribes to the topics named on the command line (never camera/image: see feedback),
// stamps every sample at arrival with CLOCK_REALTIME (the harness runs both sides on one
// machine, so robot and surface share the clock and receive - stamp is a one-way latency),
// and writes one JSON document on SIGTERM/SIGINT or after --duration:
//   command: latency_ms of every control/command (arrival - stamp_ns), arrival_ns, deadline
//            misses seen by a reader with the command profile's deadline;
//   command also: speed_sum of each (|v_xi| + |v_eta| + |omega|, 0 = a zero command) and how
//            many had a non-finite field;
//   state:   failsafe transitions [arrival_ns, failsafe, reason] of vehicle/state, and
//            [arrival_ns, commands_applied, failsafe] of every sample;
//   truth:   sim/truth (the simulator's thrusters): [arrival_ns, largest |thrust|] of every
//            sample and how many had a non-finite thrust;
//   path:    arrival_ns of every vision/path and whether it was valid;
//   feedback: vision's camera/feedback reports [arrival_ns, frames_received, bytes_received]
//            (what reached vision: the probe must not subscribe to camera/image across the
//            tether itself, since with unicast discovery every remote reader is one more copy
//            of the stream on the link).
// Not a service: no config file, stops by itself.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "camera.h"
#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "common/runtime/runtime.hpp"
#include "control.h"
#include "perception.h"
#include "sim.h"
#include "vehicle.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  namespace dds = cohelm::dds;
  CLI::App app{"tether_probe: records arrival times of cohelm topics (field harness)"};
  std::optional<int> domain;
  double duration_s = 600.0;
  std::vector<std::string> topics;
  std::string out_path;
  app.add_option("--domain", domain, "DDS domain (default $COHELM_DOMAIN)");
  app.add_option("--duration", duration_s, "stop after this long, s")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--topics", topics, "command, state, truth, path, feedback")->delimiter(',')->required();
  app.add_option("--out", out_path, "JSON file (default stdout)");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  auto want = [&](const std::string& t) {
    for (const auto& x : topics)
      if (x == t) return true;
    return false;
  };

  try {
    dds::Participant pp(dds::resolve_domain(domain));
    const dds::QosConfig qos{};
    std::optional<dds::Reader<cohelm_control_VelocityCommand>> cmd;
    std::optional<dds::Reader<cohelm_vehicle_VehicleState>> state;
    std::optional<dds::Reader<cohelm_perception_PathObservation>> path;
    std::optional<dds::Reader<cohelm_camera_CameraFeedback>> feedback;
    std::optional<dds::Reader<cohelm_sim_SimTruth>> truth;
    if (want("command"))
      cmd.emplace(pp, std::string(dds::topics::kControlCommand), dds::Profile::Command, qos);
    if (want("state")) state.emplace(pp, std::string(dds::topics::kVehicleState), dds::Profile::Sensor, qos);
    if (want("truth"))
      truth.emplace(pp, std::string(dds::topics::kSimTruth), dds::Profile::Sensor, qos, true, 64);
    if (want("path"))
      path.emplace(pp, std::string(dds::topics::kVisionPath), dds::Profile::Command, qos, true, 8);
    if (want("feedback"))
      feedback.emplace(pp, std::string(dds::topics::kCameraFeedback), dds::Profile::Sensor, qos, true, 8);

    nlohmann::json j;
    j["topics"] = topics;
    std::vector<double> lat_ms;
    std::vector<int64_t> cmd_arrival;
    uint64_t deadline_missed = 0;
    nlohmann::json failsafe = nlohmann::json::array();
    std::optional<bool> last_failsafe;
    nlohmann::json states = nlohmann::json::array();
    std::vector<double> speed_sum;
    uint64_t cmd_nonfinite = 0;
    nlohmann::json thrust = nlohmann::json::array();
    uint64_t thrust_nonfinite = 0;
    std::vector<int64_t> path_arrival;
    std::vector<int> path_valid;
    nlohmann::json reports = nlohmann::json::array();

    std::cout << "tether_probe ready" << std::endl;
    const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
    while (!g_stop.load() && std::chrono::steady_clock::now() < t_end) {
      // Block on the latency-critical stream; the others are drained every wake-up (2 ms at most).
      if (cmd)
        cmd->wait(std::chrono::milliseconds(2));
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (cmd) {
        cmd->take_each([&](const cohelm_control_VelocityCommand& c, const dds_sample_info_t&) {
          const int64_t now = dds::now_ns();
          lat_ms.push_back(static_cast<double>(now - c.stamp_ns) * 1e-6);
          cmd_arrival.push_back(now);
          const double sum = std::abs(c.v_xi_m_s) + std::abs(c.v_eta_m_s) + std::abs(c.omega_rad_s);
          if (!std::isfinite(sum)) ++cmd_nonfinite;
          speed_sum.push_back(std::isfinite(sum) ? sum : -1.0);
        });
        deadline_missed += cmd->poll_events().deadline_missed_change;
      }
      if (state) {
        state->take_each([&](const cohelm_vehicle_VehicleState& s, const dds_sample_info_t&) {
          if (!last_failsafe || *last_failsafe != s.failsafe) {
            failsafe.push_back({dds::now_ns(), s.failsafe, static_cast<int>(s.failsafe_reason)});
            last_failsafe = s.failsafe;
          }
          states.push_back({dds::now_ns(), s.commands_applied, s.failsafe});
        });
      }
      if (truth) {
        truth->take_each([&](const cohelm_sim_SimTruth& t, const dds_sample_info_t&) {
          const double f[] = {t.thrust_n_0, t.thrust_n_1, t.thrust_n_2, t.thrust_n_3};
          double m = 0.0;
          bool finite = true;
          for (double x : f) {
            finite = finite && std::isfinite(x);
            m = std::max(m, std::abs(x));
          }
          if (!finite) ++thrust_nonfinite;
          thrust.push_back({dds::now_ns(), finite ? m : -1.0});
        });
      }
      if (feedback) {
        feedback->take_each([&](const cohelm_camera_CameraFeedback& f, const dds_sample_info_t&) {
          reports.push_back({dds::now_ns(), f.frames_received, f.bytes_received});
        });
      }
      if (path) {
        path->take_each([&](const cohelm_perception_PathObservation& o, const dds_sample_info_t&) {
          path_arrival.push_back(dds::now_ns());
          path_valid.push_back(o.valid ? 1 : 0);
        });
      }
    }
    if (feedback) j["feedback"] = reports;
    if (cmd)
      j["command"] = {{"latency_ms", lat_ms},
                      {"arrival_ns", cmd_arrival},
                      {"deadline_missed", deadline_missed},
                      {"speed_sum", speed_sum},
                      {"nonfinite", cmd_nonfinite}};
    if (state) j["state"] = {{"failsafe", failsafe}, {"samples", states}};
    if (truth) j["truth"] = {{"max_abs_thrust_n", thrust}, {"nonfinite", thrust_nonfinite}};
    if (path) j["path"] = {{"arrival_ns", path_arrival}, {"valid", path_valid}};
    if (out_path.empty()) {
      std::cout << j.dump() << std::endl;
    } else {
      std::ofstream f(out_path);
      f << j.dump() << "\n";
      if (!f) {
        std::cerr << "tether_probe: cannot write " << out_path << "\n";
        return 1;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tether_probe: " << e.what() << "\n";
    return 1;
  }
}
