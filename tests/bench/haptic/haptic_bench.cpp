// Cost of one haptic loop cycle and of its parts (figures, not tests): the simulated device
// with and without its operator, the loop body, the SDL device polled on the calling thread
// (SDL_PumpEvents + reads, against SDL's virtual joystick), and the mailboxes.
#include <SDL2/SDL.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "services/haptic_console/console_node.hpp"
#include "services/haptic_console/devices/sdl_device.hpp"
#include "services/haptic_console/devices/sim_device.hpp"

namespace hc = cohelm::haptic_console;
namespace geo = cohelm::geometry;

namespace {

hc::DeviceInputs guided(double t) {
  hc::DeviceInputs in;
  in.t_s = t;
  in.dt_s = 1e-3;
  in.guidance = hc::GuidanceSample{t, 0.2, 4.0, 0.1, true, 1.0};
  return in;
}

void BM_SimDeviceNoHand(benchmark::State& st) {
  hc::SimDeviceParams p;
  p.operator_enabled = false;
  hc::SimDevice dev(hc::ConsoleParams{}, p);
  double t = 0.0;
  for (auto _ : st) benchmark::DoNotOptimize(dev.step(guided(t += 1e-3)));
}
BENCHMARK(BM_SimDeviceNoHand);

// The operator on a 20 m straight path with targets every metre, moved by a kinematic vehicle.
void BM_SimDeviceWithOperator(benchmark::State& st) {
  hc::SimDevice dev(hc::ConsoleParams{}, hc::SimDeviceParams{});
  hc::OperatorWorld w;
  w.path = geo::Path({}, {{20.0, 0.0}});
  for (int i = 1; i < 20; ++i) w.targets.push_back({{static_cast<double>(i), 0.4}, 0.08, 3});
  dev.offer(std::make_unique<hc::SimParticipant>(
      hc::SimParticipant{hc::SimOperator({}, w, hc::YawMap{}, hc::SpeedMap{}), 1}));
  const hc::YawMap h;
  geo::Pose2 q{0.0, 0.02, 0.0};
  double t = 0.0;
  hc::DeviceOutputs o;
  for (auto _ : st) {
    t += 1e-3;
    hc::DeviceInputs in = guided(t);
    in.truth = hc::TruthSample{t, q, {o.speed_m_s, 0.0}, h.omega(o.phi_y_rad)};
    o = dev.step(in);
    q.x += 1e-3 * o.speed_m_s * std::cos(q.theta);
    q.y += 1e-3 * o.speed_m_s * std::sin(q.theta);
    q.theta += 1e-3 * h.omega(o.phi_y_rad);
    if (q.x > 19.0) q = {0.0, 0.02, 0.0};
  }
  dev.collect();
}
BENCHMARK(BM_SimDeviceWithOperator);

void BM_ConsoleLoopCycleNoHand(benchmark::State& st) {
  hc::SimDeviceParams p;
  p.operator_enabled = false;
  hc::SimDevice dev(hc::ConsoleParams{}, p);
  hc::ConsoleLoop loop(dev, hc::LoopParams{});
  hc::LoopInbox in;
  hc::Latest<hc::LoopInbox> in_box;
  hc::Latest<hc::LoopOutbox> out_box;
  double t = 0.0;
  for (auto _ : st) {
    t += 1e-3;
    in.guidance = hc::GuidanceSample{t, 0.2, 4.0, 0.1, true, 1.0};
    in_box.write(in);  // the DDS thread's side, here on the same thread
    in_box.read();
    out_box.write(loop.cycle(t, 1e-3, in_box.current()));
  }
}
BENCHMARK(BM_ConsoleLoopCycleNoHand);

// An SdlDevice polled on the calling thread with one virtual joystick attached.
struct InlineSdl {
  static hc::SdlParams params() {
    hc::SdlParams p;
    p.io_thread = false;
    p.require_arm = false;
    return p;
  }
  bool up = [] {
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    return SDL_InitSubSystem(SDL_INIT_JOYSTICK) == 0;
  }();
  hc::SdlDevice dev{params(), hc::HapticParams{}, hc::SpeedMapParams{}, hc::YawMapParams{}};
  int idx{-1};
  SDL_Joystick* js{nullptr};
  InlineSdl() {
    dev.start();
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    d.naxes = 4;
    d.nbuttons = 4;
    idx = SDL_JoystickAttachVirtualEx(&d);
    js = SDL_JoystickOpen(idx);
  }
  ~InlineSdl() {
    dev.stop();
    SDL_JoystickClose(js);
    SDL_JoystickDetachVirtual(idx);
    if (up) SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
  }
};

// SDL on the loop thread (sdl.io_thread false): what one cycle's SDL calls cost.
void BM_SdlDeviceInline(benchmark::State& st) {
  InlineSdl sdl;
  hc::SdlDevice& dev = sdl.dev;
  SDL_Joystick* js = sdl.js;
  double t = 0.0;
  int i = 0;
  for (auto _ : st) {
    if (st.range(0) != 0) SDL_JoystickSetVirtualAxis(js, 0, static_cast<Sint16>((i++ % 2000) - 1000));
    benchmark::DoNotOptimize(dev.step(guided(t += 1e-3)));
  }
  st.counters["poll_mean_us"] =
      dev.timings().poll_sum_us.load() / static_cast<double>(dev.timings().polls.load());
  st.counters["poll_max_us"] = dev.timings().poll_max_us.load();
}
BENCHMARK(BM_SdlDeviceInline)->Arg(0)->Arg(1)->ArgName("axis_moves");

// The same at the loop's pace (one poll per 1 ms, 3 s): the distribution a 1 kHz loop would
// see, without the back-to-back polling above (which measures preemption more than SDL).
void BM_SdlPollAt1kHz(benchmark::State& st) {
  InlineSdl sdl;
  hc::SdlDevice& dev = sdl.dev;
  SDL_Joystick* js = sdl.js;
  std::vector<double> us;
  for (auto _ : st) {
    us.clear();
    for (int i = 0; i < 3000; ++i) {
      SDL_JoystickSetVirtualAxis(js, 0, static_cast<Sint16>((i % 2000) - 1000));
      const auto a = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(dev.step(guided(1e-3 * i)));
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::sort(us.begin(), us.end());
  st.counters["p50_us"] = us[us.size() / 2];
  st.counters["p99_us"] = us[us.size() * 99 / 100];
  st.counters["max_us"] = us.back();
}
BENCHMARK(BM_SdlPollAt1kHz)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_LatestWriteRead(benchmark::State& st) {
  hc::Latest<hc::LoopOutbox> box;
  hc::LoopOutbox o;
  for (auto _ : st) {
    ++o.cycle;
    box.write(o);
    box.read();
    benchmark::DoNotOptimize(box.current().cycle);
  }
}
BENCHMARK(BM_LatestWriteRead);

}  // namespace

// The display thread's drawing of one window (640 x 480 camera image, panel), without and
// with the HUD (arg 1), and at display.scale 2 (arg 2: a full-screen-sized window): the HUD's
// cost against the drawing it is added to, and the headroom under the 33 ms of 30 Hz.
void BM_RenderWindow(benchmark::State& st) {
  namespace hc = cohelm::haptic_console;
  const auto cam = cohelm::geometry::CameraModel::from_fov(640, 480, 1.4);
  cv::Mat img(480, 640, CV_8UC3);
  cv::randu(img, cv::Scalar(40, 40, 40), cv::Scalar(200, 200, 200));
  hc::DisplayModel m;
  m.t_s = 100.0;
  m.device_ok = true;
  m.has_path = true;
  m.path_valid = true;
  m.path_received_s = 99.99;
  m.e2_m = 0.05;
  m.hud.vehicle =
      hc::HudVehicle{99.98, 1.2, 0.3, true, false, hc::FailsafeReason::kNone, 15.6, true, 0.1, false, 19};
  m.hud.status = hc::HudStatus{99.99, hc::ControlMode::kCooperative, true, hc::AssistReason::kActive, 1.0};
  m.hud.video = {true, 99.97, 30.0, 0.08, true};
  for (auto& r : m.hud.received) r = 99.98;
  m.hud.guidance_fresh = true;
  m.hud.guidance_weight = 1.0;
  m.hud.phi_d_rad = -0.1;
  hc::DisplayParams p;
  p.hud = st.range(0) >= 1;
  p.scale = st.range(0) == 2 ? 2.0 : 1.0;
  cv::Mat out;
  for (auto _ : st) {
    hc::render(m, img, cam, p, out);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_RenderWindow)->Arg(0)->Arg(1)->Arg(2)->ArgName("hud_scale2")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
