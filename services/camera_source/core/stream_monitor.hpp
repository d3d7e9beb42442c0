// The state of the received camera stream, from what camera_source sees: datagrams on the
// port (inspected, rtp.hpp), frames out of the decoder, the decoder process starting and
// exiting, and the passing of time. Pure: the caller passes a monotonic now_s.
//
//   NO_STREAM        nothing arrived yet, or nothing for stream_timeout_s before any frame
//   WAITING_KEYFRAME packets arrive, nothing decoded yet: the decoder waits for SPS/PPS and a
//                    keyframe (BlueOS repeats SPS/PPS every 10 s), or lost sync after a loss
//   STREAMING        frames come out of the decoder
//   STOPPED          it was streaming and no packet came for stream_timeout_s
//   RESOLUTION_CHANGE the decoded size changed (one transition; STREAMING follows), or the
//                    frames have a size the calibration does not fit (held: none is published)
//   RECONNECTING     the decoder is restarted: it exited, or it decoded nothing for
//                    decode_timeout_s although a keyframe (SPS + PPS + IDR) had arrived
//
// Every change is a Transition (state + text) for the log and camera/status. tick() says
// when to (re)start the decoder; restarts are spaced by restart_backoff_s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "services/camera_source/core/rtp.hpp"

namespace cohelm::camera_source {

enum class StreamState : std::uint8_t {
  kNoStream = 0,
  kWaitingKeyframe = 1,
  kStreaming = 2,
  kStopped = 3,
  kResolutionChange = 4,
  kReconnecting = 5,
};  // the values of camera.idl's StreamState

const char* to_string(StreamState s);

struct MonitorParams {
  double stream_timeout_s{2.0};   ///< no packet for this long: NO_STREAM / STOPPED
  double frame_timeout_s{1.0};    ///< streaming, packets arrive, no frame for this long: WAITING_KEYFRAME
  double decode_timeout_s{3.0};   ///< a keyframe arrived this long ago and nothing was decoded: restart
  double restart_backoff_s{1.0};  ///< at least this long between decoder starts
};

struct Transition {
  StreamState state;
  std::string text;
};

class StreamMonitor {
 public:
  explicit StreamMonitor(const MonitorParams& p = {});

  /// One datagram arrived (valid or not). Returns whether to forward it to the decoder.
  bool on_datagram(double now_s, const RtpInfo& r);
  /// A decoded frame of width x height came out of the decoder; `refused` is empty when
  /// it is published, else why not (the calibration does not fit that size).
  void on_frame(double now_s, int width, int height, const std::string& refused = {});
  /// A decoder process was started / has exited (status: its exit status or signal).
  void on_decoder_started(double now_s);
  void on_decoder_exited(double now_s, const std::string& how);

  /// Advances time. True when a decoder should be started now (none runs and the backoff
  /// passed, or the running one is to be replaced: the caller then stops it, without
  /// on_decoder_exited, and starts a new one with on_decoder_started).
  bool tick(double now_s);

  StreamState state() const { return state_; }
  bool decoder_running() const { return running_; }
  /// Transitions since the last call, oldest first.
  std::vector<Transition> take_transitions();
  const std::string& last_text() const { return last_text_; }

  std::uint64_t packets() const { return packets_; }
  std::uint64_t bad_packets() const { return bad_; }
  const char* last_bad_reason() const { return last_bad_; }
  std::uint64_t frames() const { return frames_; }        ///< decoded
  std::uint64_t published() const { return published_; }  ///< decoded and publishable
  std::uint64_t refused() const { return refused_; }
  std::uint32_t decoder_restarts() const { return starts_ > 0 ? starts_ - 1 : 0; }
  std::uint32_t resolution_changes() const { return res_changes_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// Since the last frame, s; -1 before the first.
  double since_last_frame_s(double now_s) const { return last_frame_s_ < 0 ? -1.0 : now_s - last_frame_s_; }

 private:
  void go(StreamState s, std::string text);

  MonitorParams p_;
  StreamState state_{StreamState::kNoStream};
  std::vector<Transition> pending_;
  std::string last_text_;
  bool running_{false};
  bool replace_{false};
  double last_start_s_{-1e9};
  double last_packet_s_{-1.0};
  double last_frame_s_{-1.0};
  double keyframe_s_{-1.0};  ///< SPS + PPS + IDR all seen (since the decoder started) at this time
  bool sps_{false}, pps_{false};
  bool ever_streamed_{false};
  std::uint64_t packets_{0}, bad_{0}, frames_{0}, published_{0}, refused_{0};
  const char* last_bad_{""};
  std::uint32_t starts_{0}, res_changes_{0};
  int width_{0}, height_{0};
};

}  // namespace cohelm::camera_source
