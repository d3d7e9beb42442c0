#include "services/haptic_console/console_log.hpp"

#include "services/haptic_console/wire_enums.hpp"

namespace cohelm::haptic_console {

void log_output_changes(spdlog::logger& log, const LoopOutbox& o, const LoopOutbox& last) {
  const bool first = last.cycle == 0;
  if (first || o.mode_request != last.mode_request)
    log.info("mode request {}", mode_request_name(o.mode_request));
  if (first || o.dev.device_ok != last.dev.device_ok)
    log.info(o.dev.device_ok ? "device ok" : "device missing: zero input, device_ok false");
  if (!first && o.dev.armed != last.dev.armed)
    log.info(o.dev.armed ? "input armed" : "input disarmed: zero input");
  if (o.dev.haptic.guidance_fresh != last.dev.haptic.guidance_fresh)
    log.info(o.dev.haptic.guidance_fresh ? "guidance fresh" : "guidance stale or absent: centring only");
  if (!first && o.dev.assist_off != last.dev.assist_off)
    log.info(o.dev.assist_off ? "assist-off button held" : "assist-off button released");
  if (o.dev.arm_requests != last.dev.arm_requests)
    log.info("pilot asks to {} the vehicle (request {})", arm_request_name(o.dev.arm_request),
             o.dev.arm_requests);
  if (o.dev.arm_refused != last.dev.arm_refused) log.warn("arm chord refused: centre both sticks first");
  if (o.dev.markers != last.dev.markers) log.info("marker {} set", o.dev.markers);
  if (!first && o.dev.speed_gain != last.dev.speed_gain)
    log.info("speed gain {:.0f} %", 100.0 * o.dev.speed_gain);
}

void log_device_events(spdlog::logger& log, SdlDevice& sdl, const SdlParams& p, bool& no_ff_warned) {
  SdlEvent e;
  while (sdl.pop_event(e)) {
    switch (e.kind) {
      case SdlEvent::Kind::kConnected:
        log.info("joystick connected: '{}'", e.text);
        break;
      case SdlEvent::Kind::kRemoved:
        log.warn("joystick {}: input zeroed, force released, waiting for it to come back", e.text);
        break;
      case SdlEvent::Kind::kForceFeedback:
        log.info("force feedback on '{}' (constant effect, {} N at full level)", e.text, p.force_max_n);
        break;
      case SdlEvent::Kind::kNoForceFeedback:
        if (!no_ff_warned) {
          no_ff_warned = true;
          log.warn("no force feedback ({}): running as a plain joystick, no guidance force", e.text);
        }
        break;
      case SdlEvent::Kind::kMappings:
        log.info("SDL: {} ({})", e.text, p.mapping_file);
        break;
      case SdlEvent::Kind::kError:
        log.error("SDL: {}", e.text);
        break;
    }
  }
}

void log_loop_summary(spdlog::logger& log, const LoopTiming& timing, const SdlDevice* sdl, const SdlParams& p,
                      const DisplayWindow* display) {
  log.info("haptic loop statistics: {}", loop_summary_text(timing.summary()));
  if (sdl != nullptr) {
    const SdlTimings& t = sdl->timings();
    const auto polls = t.polls.load();
    const auto updates = t.updates.load();
    log.info(
        "SDL ({}): {} polls, mean {:.1f} us, max {:.1f} us; {} effect updates, mean {:.1f} us, max {:.1f} us",
        p.io_thread ? "device thread" : "loop thread", polls,
        polls > 0 ? t.poll_sum_us.load() / static_cast<double>(polls) : 0.0, t.poll_max_us.load(), updates,
        updates > 0 ? t.update_sum_us.load() / static_cast<double>(updates) : 0.0, t.update_max_us.load());
  }
  if (display != nullptr)
    log.info("display: {} frames drawn, {} decode errors, longest draw {:.1f} ms", display->frames_drawn(),
             display->decode_errors(), display->draw_max_ms());
}

}  // namespace cohelm::haptic_console
