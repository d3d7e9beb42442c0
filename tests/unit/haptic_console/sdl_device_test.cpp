// The SDL device against SDL's virtual joystick (headless: no video subsystem), and the
// console loop around a device: axes and buttons arrive mapped, arming, the no-force-feedback
// path, unplug and re-plug, the device thread, the mode button, and that a loop cycle
// allocates nothing.
#include <SDL2/SDL.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "services/haptic_console/console_node.hpp"
#include "services/haptic_console/devices/mono_clock.hpp"
#include "services/haptic_console/devices/sdl_device.hpp"
#include "services/haptic_console/devices/sim_device.hpp"

// Counts heap allocations made by the thread that sets g_count_allocs: malloc, calloc and
// realloc are interposed (operator new and SDL both end up there).
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
namespace {
thread_local bool g_count_allocs = false;
std::atomic<long> g_allocs{0};
}  // namespace
extern "C" void* malloc(std::size_t n) {
  if (g_count_allocs) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) {
  if (g_count_allocs) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_count_allocs) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

namespace cohelm::haptic_console {
namespace {

constexpr Sint16 kAxisMax = 32767;

// A virtual gamepad (SDL maps it by itself: axis i and button i are GameController axis i and
// button i), as the test's own handle on it.
class VirtualStick {
 public:
  VirtualStick() {
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    d.naxes = 4;
    d.nbuttons = SDL_CONTROLLER_BUTTON_MAX;
    d.name = "cohelm virtual stick";
    index_ = SDL_JoystickAttachVirtualEx(&d);
    js_ = index_ >= 0 ? SDL_JoystickOpen(index_) : nullptr;
  }
  ~VirtualStick() { detach(); }
  bool ok() const { return js_ != nullptr; }
  void axis(int a, Sint16 v) { SDL_JoystickSetVirtualAxis(js_, a, v); }
  void button(int b, bool down) { SDL_JoystickSetVirtualButton(js_, b, down ? 1 : 0); }
  void button(PadButton b, bool down) { button(static_cast<int>(b), down); }
  void detach() {
    if (js_ == nullptr) return;
    SDL_JoystickClose(js_);
    SDL_JoystickDetachVirtual(index_);
    js_ = nullptr;
  }

 private:
  int index_{-1};
  SDL_Joystick* js_{nullptr};
};

// Keeps the joystick subsystem up for the test's virtual devices (SDL counts the inits).
class SdlSubsystem {
 public:
  SdlSubsystem() {
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    ok_ = SDL_InitSubSystem(SDL_INIT_JOYSTICK) == 0;
  }
  ~SdlSubsystem() {
    if (ok_) SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
  }
  bool ok() const { return ok_; }

 private:
  bool ok_{false};
};

SdlParams inline_params() {
  SdlParams p;
  p.io_thread = false;
  return p;
}

struct Clock {
  double t{0.0};
  DeviceInputs next(double dt = 1e-3) {
    t += dt;
    DeviceInputs in;
    in.t_s = t;
    in.dt_s = dt;
    return in;
  }
};

// Holds `buttons` for hold_s of 1 ms cycles, then releases them for 50 ms (past the debounce).
template <class Step>
DeviceOutputs press(VirtualStick& vs, std::initializer_list<PadButton> buttons, Step step,
                    double hold_s = 0.05) {
  for (PadButton b : buttons) vs.button(b, true);
  for (int i = 0; i < static_cast<int>(hold_s * 1000.0); ++i) step();
  for (PadButton b : buttons) vs.button(b, false);
  DeviceOutputs o;
  for (int i = 0; i < 50; ++i) o = step();
  return o;
}
// The default arm chord (start + back held 0.5 s).
const std::initializer_list<PadButton> kChord{PadButton::kStart, PadButton::kBack};

std::vector<SdlEvent::Kind> drain_events(SdlDevice& d) {
  std::vector<SdlEvent::Kind> out;
  SdlEvent e;
  while (d.pop_event(e)) out.push_back(e.kind);
  return out;
}

TEST(SdlDevice, AxesAndButtonsArriveMappedAfterArming) {
  SdlSubsystem sdl;
  ASSERT_TRUE(sdl.ok()) << SDL_GetError();
  SdlDevice dev(inline_params(), HapticParams{}, SpeedMapParams{}, YawMapParams{});
  dev.start();
  Clock clk;
  EXPECT_FALSE(dev.step(clk.next()).device_ok) << "no joystick yet";
  VirtualStick vs;
  ASSERT_TRUE(vs.ok()) << SDL_GetError();
  DeviceOutputs o = dev.step(clk.next());
  EXPECT_TRUE(o.device_ok) << "hot-plugged joystick opened";
  EXPECT_FALSE(o.armed);
  EXPECT_EQ(dev.connects(), 1u);

  // Deflected but not armed: zero input.
  vs.axis(0, -kAxisMax / 2);
  vs.axis(1, -kAxisMax);
  o = dev.step(clk.next());
  EXPECT_EQ(o.phi_y_rad, 0.0);
  EXPECT_EQ(o.stick_x, 0.0);
  EXPECT_EQ(o.speed_m_s, 0.0);

  // Arm with the stick centred: the chord, which also asks the vehicle to arm.
  vs.axis(0, 0);
  vs.axis(1, 0);
  const auto step = [&] { return dev.step(clk.next()); };
  o = press(vs, kChord, step, 0.3);
  EXPECT_FALSE(o.armed) << "the chord held 0.3 s of 0.5 s does nothing";
  EXPECT_EQ(o.arm_requests, 0u);
  o = press(vs, kChord, step, 0.6);
  EXPECT_TRUE(o.armed);
  EXPECT_EQ(o.arm_refused, 0u);
  EXPECT_EQ(o.arm_request, ArmRequest::kArm);
  EXPECT_EQ(o.arm_requests, 1u);

  // SDL axis 0 < 0 is LEFT: phi_y > 0. Half deflection through the 2 % dead band:
  // (16383/32767 - 0.02) / 0.98 of the 0.35 rad travel.
  vs.axis(0, -16383);
  vs.axis(1, -kAxisMax);                      // full forward
  vs.button(PadButton::kLeftShoulder, true);  // assist-off held
  for (int i = 0; i < 30; ++i) o = dev.step(clk.next());
  const double lat = (16383.0 / 32767.0 - 0.02) / 0.98;
  EXPECT_NEAR(o.phi_y_rad, lat * 0.35, 1e-9);
  EXPECT_NEAR(o.stick_x, 1.0, 1e-12);
  EXPECT_NEAR(o.speed_m_s, 0.3, 1e-12) << "full forward = v_forward_max";
  EXPECT_NEAR(o.omega_d_rad_s, YawMap().omega(lat * 0.35), 1e-12);
  EXPECT_TRUE(o.assist_off);
  // Right and back: phi_y < 0, reverse speed.
  vs.axis(0, kAxisMax);
  vs.axis(1, kAxisMax);
  vs.button(PadButton::kLeftShoulder, false);
  for (int i = 0; i < 30; ++i) o = dev.step(clk.next());
  EXPECT_NEAR(o.phi_y_rad, -0.35, 1e-9);
  EXPECT_NEAR(o.speed_m_s, -0.15, 1e-12) << "full back = -v_reverse_max";
  EXPECT_FALSE(o.assist_off);
  // Inside the dead band: exactly zero.
  vs.axis(0, static_cast<Sint16>(0.015 * kAxisMax));
  o = dev.step(clk.next());
  EXPECT_EQ(o.phi_y_rad, 0.0);

  // Mode toggle, marker: each press counts once; a bounce shorter than the debounce not at all.
  for (int i = 0; i < 3; ++i) o = press(vs, {PadButton::kY}, step);
  EXPECT_EQ(o.mode_toggles, 3u);
  o = press(vs, {PadButton::kX}, step);
  o = press(vs, {PadButton::kX}, step, 0.005);
  EXPECT_EQ(o.markers, 1u) << "5 ms bounce ignored";
  // Speed gain: down two steps of five, V scaled by the loop (here the device's own 1.0 -> 0.6).
  press(vs, {PadButton::kDpadDown}, step);
  o = press(vs, {PadButton::kDpadDown}, step);
  EXPECT_NEAR(o.speed_gain, 0.6, 1e-12);
  o = press(vs, {PadButton::kDpadUp}, step);
  EXPECT_NEAR(o.speed_gain, 0.8, 1e-12);
  // The disarm button: one press, whatever the sticks say; input and vehicle disarmed.
  vs.axis(1, -kAxisMax);
  o = press(vs, {PadButton::kB}, step);
  EXPECT_FALSE(o.armed);
  EXPECT_EQ(o.arm_request, ArmRequest::kDisarm);
  EXPECT_EQ(o.arm_requests, 2u);
  EXPECT_EQ(o.stick_x, 0.0);
  dev.stop();
}

TEST(SdlDevice, TheChordIsRefusedOffCentreAndDisarmsAnArmedVehicle) {
  SdlSubsystem sdl;
  ASSERT_TRUE(sdl.ok());
  SdlDevice dev(inline_params(), HapticParams{}, SpeedMapParams{}, YawMapParams{});
  dev.start();
  VirtualStick vs;
  Clock clk;
  std::optional<bool> vehicle_armed = false;
  const auto step = [&] {
    DeviceInputs in = clk.next();
    in.vehicle_armed = vehicle_armed;
    return dev.step(in);
  };
  step();
  vs.axis(1, -kAxisMax / 2);  // half forward: not centred
  DeviceOutputs o = press(vs, kChord, step, 0.6);
  EXPECT_FALSE(o.armed);
  EXPECT_EQ(o.arm_refused, 1u);
  EXPECT_EQ(o.arm_requests, 0u) << "a refused chord asks nothing";
  vs.axis(1, 0);
  o = press(vs, kChord, step, 0.6);
  EXPECT_TRUE(o.armed);
  EXPECT_EQ(o.arm_request, ArmRequest::kArm);
  vehicle_armed = true;  // vehicle/state says so
  vs.axis(1, -kAxisMax / 2);
  o = press(vs, kChord, step, 0.6);
  EXPECT_FALSE(o.armed) << "the chord on an armed vehicle disarms, sticks anywhere";
  EXPECT_EQ(o.arm_request, ArmRequest::kDisarm);
  EXPECT_EQ(o.arm_requests, 2u);
  EXPECT_EQ(o.stick_x, 0.0);
  dev.stop();
}

TEST(SdlDevice, WithoutForceFeedbackItWarnsAndRunsAsAPlainJoystick) {
  SdlSubsystem sdl;
  ASSERT_TRUE(sdl.ok());
  SdlParams p = inline_params();
  p.require_arm = false;
  SdlDevice dev(p, HapticParams{}, SpeedMapParams{}, YawMapParams{});
  dev.start();
  VirtualStick vs;
  Clock clk;
  DeviceInputs in = clk.next();
  DeviceOutputs o = dev.step(in);
  ASSERT_TRUE(o.device_ok);
  EXPECT_EQ(dev.no_force_feedback(), 1u);
  const auto kinds = drain_events(dev);
  ASSERT_EQ(kinds.size(), 2u);
  EXPECT_EQ(kinds[0], SdlEvent::Kind::kConnected);
  EXPECT_EQ(kinds[1], SdlEvent::Kind::kNoForceFeedback);
  // The controller still computes a guidance force (the display shows it); nothing is sent.
  for (int i = 0; i < 300; ++i) {
    in = clk.next();
    in.guidance = GuidanceSample{in.t_s, 0.2, 4.0, 0.1, true, 1.0};
    o = dev.step(in);
  }
  EXPECT_GT(o.haptic.motor_force_n, 0.5) << "toward phi_d = 0.2 from phi_y = 0";
  EXPECT_TRUE(o.haptic.guidance_fresh);
  EXPECT_EQ(dev.timings().updates.load(), 0u) << "no effect to update";
  EXPECT_EQ(dev.no_force_feedback(), 1u) << "once per connection, not per cycle";
  dev.stop();
}

TEST(SdlDevice, UnpluggingZeroesTheInputAndReplugWaitsForArming) {
  SdlSubsystem sdl;
  ASSERT_TRUE(sdl.ok());
  SdlDevice dev(inline_params(), HapticParams{}, SpeedMapParams{}, YawMapParams{});
  dev.start();
  Clock clk;
  auto vs = std::make_unique<VirtualStick>();
  dev.step(clk.next());
  press(
      *vs, kChord, [&] { return dev.step(clk.next()); }, 0.6);
  vs->axis(0, -kAxisMax);
  vs->axis(1, -kAxisMax);
  vs->button(PadButton::kLeftShoulder, true);
  for (int i = 0; i < 30; ++i) dev.step(clk.next());
  DeviceInputs in = clk.next();
  in.guidance = GuidanceSample{in.t_s, -0.2, 4.0, 0.1, true, 1.0};
  DeviceOutputs o = dev.step(in);
  ASSERT_TRUE(o.armed);
  ASSERT_GT(o.phi_y_rad, 0.3);
  ASSERT_TRUE(o.assist_off);

  vs->detach();
  in = clk.next();
  in.guidance = GuidanceSample{in.t_s, -0.2, 4.0, 0.1, true, 1.0};
  o = dev.step(in);
  EXPECT_FALSE(o.device_ok);
  EXPECT_FALSE(o.armed);
  EXPECT_EQ(o.phi_y_rad, 0.0);
  EXPECT_EQ(o.stick_x, 0.0);
  EXPECT_EQ(o.speed_m_s, 0.0);
  EXPECT_FALSE(o.assist_off);
  EXPECT_EQ(o.haptic.motor_force_n, 0.0) << "device error releases all force";
  EXPECT_EQ(dev.removals(), 1u);
  const auto kinds = drain_events(dev);
  EXPECT_EQ(kinds.back(), SdlEvent::Kind::kRemoved);

  // Plugged in again: found, but held at zero until armed again.
  VirtualStick again;
  again.axis(1, -kAxisMax);
  o = dev.step(clk.next());
  EXPECT_TRUE(o.device_ok);
  EXPECT_FALSE(o.armed);
  EXPECT_EQ(o.stick_x, 0.0);
  EXPECT_EQ(dev.connects(), 2u);
  dev.stop();
}

TEST(SdlDevice, TheDeviceThreadDeliversReadingsAndDetachment) {
  SdlParams p;
  p.io_thread = true;
  p.require_arm = false;
  SdlDevice dev(p, HapticParams{}, SpeedMapParams{}, YawMapParams{});
  dev.start();  // SDL initialised on the device thread
  // The loop's clock must be CLOCK_MONOTONIC, as the device thread's.
  const auto mono = [] { return mono_now_s(); };
  auto step_until = [&](auto pred, double timeout_s) {
    const double end = mono() + timeout_s;
    DeviceOutputs o;
    double prev = mono();
    while (mono() < end) {
      DeviceInputs in;
      in.t_s = mono();
      in.dt_s = in.t_s - prev;
      prev = in.t_s;
      o = dev.step(in);
      if (pred(o)) return std::optional<DeviceOutputs>(o);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return std::optional<DeviceOutputs>();
  };
  VirtualStick vs;  // attached from this thread while the device thread pumps SDL
  ASSERT_TRUE(vs.ok()) << SDL_GetError();
  ASSERT_TRUE(step_until([](const DeviceOutputs& o) { return o.device_ok; }, 2.0))
      << "found by the device thread";
  vs.axis(0, -kAxisMax);
  const auto left = step_until([](const DeviceOutputs& o) { return o.phi_y_rad > 0.34; }, 2.0);
  ASSERT_TRUE(left);
  EXPECT_NEAR(left->phi_y_rad, 0.35, 1e-9);
  vs.detach();
  const auto gone = step_until([](const DeviceOutputs& o) { return !o.device_ok; }, 2.0);
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->phi_y_rad, 0.0);
  // The device thread polls at io_rate_hz (1 kHz) whatever the loop does (slower only when
  // the machine is starved: it skips, never bursts).
  const SdlTimings& tm = dev.timings();
  const auto polls0 = tm.polls.load();
  const double t0 = mono();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double rate_hz = static_cast<double>(tm.polls.load() - polls0) / (mono() - t0);
  EXPECT_GT(rate_hz, 500.0);
  EXPECT_LT(rate_hz, 1050.0);
  const auto polls = tm.polls.load();
  std::printf("SDL poll on the device thread: %llu polls, mean %.1f us, max %.1f us\n",
              static_cast<unsigned long long>(polls), tm.poll_sum_us.load() / static_cast<double>(polls),
              tm.poll_max_us.load());
  dev.stop();
}

TEST(SdlDevice, AStalledDeviceThreadCountsAsADeviceError) {
  SdlParams p;
  p.io_thread = true;
  p.require_arm = false;
  SdlDevice dev(p, HapticParams{}, SpeedMapParams{}, YawMapParams{});
  dev.start();
  VirtualStick vs;
  const auto mono = [] { return mono_now_s(); };
  DeviceInputs in;
  bool ok = false;
  for (int i = 0; i < 2000 && !ok; ++i) {
    in.t_s = mono();
    in.dt_s = 1e-3;
    ok = dev.step(in).device_ok;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(ok);
  dev.stop();  // the device thread ends: its last reading ages
  in.t_s = mono() + p.reading_timeout_s + 0.01;
  in.guidance = GuidanceSample{in.t_s, 0.2, 4.0, 0.1, true, 1.0};
  const DeviceOutputs o = dev.step(in);
  EXPECT_FALSE(o.device_ok);
  EXPECT_EQ(o.haptic.motor_force_n, 0.0);
}

TEST(ConsoleLoop, ModeRequestFollowsDefaultTrialAndTheModeButton) {
  SdlSubsystem sdl;
  ASSERT_TRUE(sdl.ok());
  SdlParams p = inline_params();
  p.require_arm = false;
  SdlDevice dev(p, HapticParams{}, SpeedMapParams{}, YawMapParams{});
  LoopParams lp;
  lp.default_mode = ModeRequest::kMc;
  ConsoleLoop loop(dev, lp);
  dev.start();
  VirtualStick vs;
  LoopInbox in;
  double t = 0.0;
  auto cyc = [&] { return loop.cycle(t += 1e-3, 1e-3, in); };
  EXPECT_EQ(cyc().mode_request, ModeRequest::kMc);
  auto toggle = [&] {
    vs.button(PadButton::kY, true);
    for (int i = 0; i < 30; ++i) cyc();
    vs.button(PadButton::kY, false);
    for (int i = 0; i < 30; ++i) cyc();
    return cyc();
  };
  EXPECT_EQ(toggle().mode_request, ModeRequest::kCc) << "one press toggles";
  in.trial_seq = 1;
  in.trial_mode = ModeRequest::kMc;
  EXPECT_EQ(cyc().mode_request, ModeRequest::kMc) << "a trial sets the mode";
  EXPECT_EQ(cyc().mode_request, ModeRequest::kMc) << "... once, not every cycle";
  EXPECT_EQ(toggle().mode_request, ModeRequest::kCc) << "the button still works after the trial";
  dev.stop();
}

TEST(ConsoleLoop, ACycleAllocatesNothingWithTheSdlOrTheHandlessSimDevice) {
  {
    g_allocs = 0;
    g_count_allocs = true;
    const std::vector<double> v(100, 1.0);  // the counter sees what the cycles would do
    g_count_allocs = false;
    ASSERT_EQ(g_allocs.load(), 1) << v.size();
  }
  SdlSubsystem sdl;
  ASSERT_TRUE(sdl.ok());
  SdlParams p = inline_params();
  p.require_arm = false;
  SdlDevice sdl_dev(p, HapticParams{}, SpeedMapParams{}, YawMapParams{});
  SimDeviceParams sp;
  sp.operator_enabled = false;
  SimDevice sim_dev(ConsoleParams{}, sp);
  VirtualStick vs;
  for (Device* d : {static_cast<Device*>(&sdl_dev), static_cast<Device*>(&sim_dev)}) {
    ConsoleLoop loop(*d, LoopParams{});
    d->start();
    LoopInbox in;
    in.guidance = GuidanceSample{0.0, 0.2, 4.0, 0.1, true, 1.0};
    in.status = StatusSample{0.0, ControlMode::kCooperative, true, AssistReason::kActive};
    double t = 0.0;
    for (int i = 0; i < 100; ++i) loop.cycle(t += 1e-3, 1e-3, in);  // warm-up: SDL's queue, the device open
    g_allocs = 0;
    g_count_allocs = true;
    LoopOutbox o;
    for (int i = 0; i < 5000; ++i) {
      in.guidance->received_s = t;
      vs.axis(0, static_cast<Sint16>(i % 2000));  // joystick events every cycle
      o = loop.cycle(t += 1e-3, 1e-3, in);
    }
    g_count_allocs = false;
    EXPECT_EQ(g_allocs.load(), 0) << "allocations in 5000 cycles";
    EXPECT_TRUE(o.dev.device_ok);
    d->stop();
  }
}

// The bench's and the demo's device: the simulated operator steering a kinematic vehicle
// along a 20 m straight with a target every metre (glances, judgements, the delay line).
TEST(ConsoleLoop, ACycleAllocatesNothingWithTheSimulatedOperatorSteering) {
  SimDevice dev(ConsoleParams{}, SimDeviceParams{});
  OperatorWorld w;
  w.path = geometry::Path({}, {{20.0, 0.0}});
  for (int i = 1; i < 20; ++i) w.targets.push_back({{static_cast<double>(i), 0.4}, 0.08, 3});
  dev.offer(std::make_unique<SimParticipant>(SimParticipant{SimOperator({}, w, YawMap{}, SpeedMap{}), 1}));
  ConsoleLoop loop(dev, LoopParams{});
  dev.start();
  const YawMap h;
  geometry::Pose2 q{0.0, 0.02, 0.0};
  LoopInbox in;
  in.status = StatusSample{0.0, ControlMode::kManual, false, AssistReason::kActive};
  LoopOutbox o;
  double t = 0.0;
  std::uint32_t judged = 0;
  const auto drive = [&](int cycles) {
    for (int i = 0; i < cycles; ++i) {
      t += 1e-3;
      in.truth = TruthSample{t, q, {o.dev.speed_m_s, 0.0}, h.omega(o.dev.phi_y_rad)};
      in.status->received_s = t;
      o = loop.cycle(t, 1e-3, in);
      q.x += 1e-3 * o.dev.speed_m_s * std::cos(q.theta);
      q.y += 1e-3 * o.dev.speed_m_s * std::sin(q.theta);
      q.theta += 1e-3 * h.omega(o.dev.phi_y_rad);
    }
  };
  drive(2000);  // warm-up: the participant adopted, the first percepts
  dev.collect();
  g_allocs = 0;
  g_count_allocs = true;
  drive(30000);  // 30 s of steering: several targets seen and judged
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0) << "allocations in 30000 cycles with the operator";
  RecognitionEvent e;
  while (dev.pop_recognition(e)) ++judged;
  EXPECT_GT(q.x, 2.0) << "the operator drove";
  EXPECT_GE(judged, 1U) << "... and judged targets on the way";
  dev.stop();
}

TEST(ConsoleLoop, TheHandlessSimStickSettlesAtTheGuidanceAndCentresWhenItGoesStale) {
  SimDeviceParams sp;
  sp.operator_enabled = false;
  SimDevice dev(ConsoleParams{}, sp);
  ConsoleLoop loop(dev, LoopParams{});
  LoopInbox in;
  double t = 0.0;
  LoopOutbox o;
  for (int i = 0; i < 3000; ++i) {  // 3 s of guidance at 50 Hz
    t += 1e-3;
    if (i % 20 == 0) in.guidance = GuidanceSample{t, 0.2, 4.0, 0.1, true, 1.0};
    o = loop.cycle(t, 1e-3, in);
  }
  EXPECT_NEAR(o.dev.phi_y_rad, 0.2, 1e-3);
  EXPECT_TRUE(o.dev.haptic.guidance_fresh);
  // The guidance stops: stale after 0.1 s, faded out 0.25 s later, centred by the spring.
  for (int i = 0; i < 3000; ++i) o = loop.cycle(t += 1e-3, 1e-3, in);
  EXPECT_FALSE(o.dev.haptic.guidance_fresh);
  EXPECT_EQ(o.dev.haptic.weight, 0.0);
  EXPECT_NEAR(o.dev.phi_y_rad, 0.0, 2e-3);
  // A late wake-up is clamped to dt_max_s, not integrated as one long step.
  const double before = o.dev.phi_y_rad;
  o = loop.cycle(t += 5.0, 5.0, in);
  EXPECT_NEAR(o.dev.phi_y_rad, before, 1e-3);
}

}  // namespace
}  // namespace cohelm::haptic_console

namespace cohelm::haptic_console {
namespace {

// The sim device's scripted buttons through the same logic as a pad's, and the loop around
// it: the chord's meaning follows vehicle/state, the gain scales V, markers count.
TEST(ConsoleLoop, ScriptedButtonsGiveArmRequestsByTheVehicleStateMarkersAndTheGain) {
  SimDeviceParams sp;
  sp.operator_enabled = false;
  sp.fixed_stick_x = 1.0;  // full forward: 0.3 m/s
  std::string why;
  const auto script = parse_button_script(
      "0.1 start+back 0.6; 1.0 start+back 0.6; 2.0 x 0.05; 2.2 x 0.05; 2.4 dpdown 0.05; 3.0 b 0.05", &why);
  ASSERT_TRUE(script) << why;
  sp.button_script = *script;
  SimDevice dev(ConsoleParams{}, sp);
  ConsoleLoop loop(dev, LoopParams{});
  LoopInbox in;
  double t = 0.0;
  LoopOutbox o;
  auto run_to = [&](double end_s, std::optional<bool> armed) {
    while (t < end_s) {
      t += 1e-3;
      if (armed) in.vehicle = VehicleArmSample{t, *armed};
      o = loop.cycle(t, 1e-3, in);
    }
  };
  run_to(0.9, false);  // the vehicle reports disarmed: the chord arms
  EXPECT_EQ(o.dev.arm_request, ArmRequest::kArm);
  EXPECT_EQ(o.dev.arm_requests, 1u);
  EXPECT_NEAR(o.dev.speed_m_s, 0.3, 1e-9);
  run_to(1.9, true);  // now armed: the same chord disarms
  EXPECT_EQ(o.dev.arm_request, ArmRequest::kDisarm);
  EXPECT_EQ(o.dev.arm_requests, 2u);
  run_to(2.9, true);
  EXPECT_EQ(o.dev.markers, 2u);
  EXPECT_NEAR(o.dev.speed_gain, 0.8, 1e-12);
  EXPECT_NEAR(o.dev.speed_m_s, 0.8 * 0.3, 1e-9) << "the loop applies the gain to V";
  EXPECT_NEAR(o.dev.stick_x, 1.0, 1e-12) << "the stick itself is not scaled";
  run_to(3.5, true);
  EXPECT_EQ(o.dev.arm_request, ArmRequest::kDisarm);
  EXPECT_EQ(o.dev.arm_requests, 3u) << "the disarm button: a new request even when it repeats";
  // vehicle/state gone stale (> loop.vehicle_state_timeout_s): unknown, a chord would arm.
  EXPECT_FALSE(parse_button_script("1 start+nope 0.5", &why));
  EXPECT_NE(why.find("nope"), std::string::npos) << why;
}

TEST(SdlDevice, AMappingFileSDLCannotReadFailsTheStart) {
  SdlParams p = inline_params();
  p.mapping_file = "/nonexistent/cohelm_pad_mappings.txt";
  SdlDevice dev(p, HapticParams{}, SpeedMapParams{}, YawMapParams{});
  try {
    dev.start();
    FAIL() << "started with a missing mapping file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sdl.mapping_file"), std::string::npos) << e.what();
  }
  dev.stop();
}

}  // namespace
}  // namespace cohelm::haptic_console
