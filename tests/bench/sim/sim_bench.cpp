// Simulator throughput: how many fixed steps per second the dynamics core runs, for the
// full SimVehicle step (controller + allocation + thruster lag + RK4 + current) and its
// parts. items_per_second of BM_SimVehicleStep is simulator steps per second; divide by
// the integration rate (500 Hz) for the real-time factor of one vehicle on one core.
#include <benchmark/benchmark.h>

#include <cmath>

#include "services/vehicle_io/core/sim/command_gate.hpp"
#include "services/vehicle_io/core/sim/sim_vehicle.hpp"

namespace sim = cohelm::vehicle_io::sim;

namespace {

constexpr double kStep = 1.0 / 500.0;

sim::SimVehicleParams with_current() {
  sim::SimVehicleParams p;
  p.current = {0.05, 0.02, 0.03, 20.0, 7};
  return p;
}

// A setpoint that keeps the controller, the allocator and the Coriolis terms busy.
sim::BodyVelocity setpoint(long i) {
  const double t = static_cast<double>(i) * kStep;
  return {0.4 + 0.2 * std::sin(0.5 * t), 0.1 * std::cos(0.3 * t), 0.3 * std::sin(0.7 * t)};
}

void BM_SimVehicleStep(benchmark::State& state) {
  sim::SimVehicle v(with_current());
  long i = 0;
  for (auto _ : state) {
    v.set_setpoint(setpoint(i++));
    v.step(kStep);
    benchmark::DoNotOptimize(v.pose());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kStep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimVehicleStep);

// Saturated: surge far beyond the thrusters plus yaw, so the yaw-first path runs every step.
void BM_SimVehicleStepSaturated(benchmark::State& state) {
  sim::SimVehicle v(with_current());
  v.set_setpoint({3.0, 0.0, 1.0});
  for (auto _ : state) {
    v.step(kStep);
    benchmark::DoNotOptimize(v.pose());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimVehicleStepSaturated);

// One node cycle: gate + 10 internal steps (a 50 Hz loop over a 500 Hz simulation).
void BM_GateAndStep20ms(benchmark::State& state) {
  sim::CommandGate gate;
  sim::SimVehicle v(with_current());
  long i = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(i) * 0.02;
    gate.submit(setpoint(i * 10), t);
    v.set_setpoint(gate.update(t).setpoint);
    v.step(0.02);
    ++i;
    benchmark::DoNotOptimize(v.pose());
  }
  state.SetItemsProcessed(state.iterations() * 10);
}
BENCHMARK(BM_GateAndStep20ms);

void BM_RigidBodyRk4Step(benchmark::State& state) {
  sim::RigidBodyModel m;
  const sim::Tau tau{20.0, 5.0, 0.5};
  for (auto _ : state) {
    m.step(kStep, tau, {0.05, 0.02});
    benchmark::DoNotOptimize(m.state());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RigidBodyRk4Step);

void BM_Allocate(benchmark::State& state) {
  const sim::ThrustAllocator a;
  double x = 0.0;
  for (auto _ : state) {
    x += 0.37;
    if (x > 250.0) x = 0.0;
    benchmark::DoNotOptimize(a.allocate({x, 0.3 * x, 3.0}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Allocate);

}  // namespace

BENCHMARK_MAIN();
