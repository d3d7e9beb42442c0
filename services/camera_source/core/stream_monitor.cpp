#include "services/camera_source/core/stream_monitor.hpp"

#include <cstdio>

namespace cohelm::camera_source {

const char* to_string(StreamState s) {
  switch (s) {
    case StreamState::kNoStream:
      return "NO_STREAM";
    case StreamState::kWaitingKeyframe:
      return "WAITING_KEYFRAME";
    case StreamState::kStreaming:
      return "STREAMING";
    case StreamState::kStopped:
      return "STOPPED";
    case StreamState::kResolutionChange:
      return "RESOLUTION_CHANGE";
    case StreamState::kReconnecting:
      return "RECONNECTING";
  }
  return "?";
}

namespace {
std::string seconds(double a) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", a);
  return b;
}
}  // namespace

StreamMonitor::StreamMonitor(const MonitorParams& p) : p_(p) {}

void StreamMonitor::go(StreamState s, std::string text) {
  state_ = s;
  last_text_ = text;
  pending_.push_back({s, std::move(text)});
}

std::vector<Transition> StreamMonitor::take_transitions() {
  std::vector<Transition> t;
  t.swap(pending_);
  return t;
}

bool StreamMonitor::on_datagram(double now_s, const RtpInfo& r) {
  if (!r.valid) {
    ++bad_;
    last_bad_ = r.why;
    return false;
  }
  ++packets_;
  last_packet_s_ = now_s;
  if (running_) {
    sps_ = sps_ || r.has_sps;
    pps_ = pps_ || r.has_pps;
    if (keyframe_s_ < 0 && sps_ && pps_ && r.has_idr) keyframe_s_ = now_s;
  }
  if (state_ == StreamState::kNoStream || state_ == StreamState::kStopped)
    go(StreamState::kWaitingKeyframe,
       "packets arrive; waiting for SPS/PPS and a keyframe (BlueOS repeats them every 10 s)");
  return running_;
}

void StreamMonitor::on_frame(double now_s, int w, int h, const std::string& refused) {
  ++frames_;
  last_frame_s_ = now_s;
  ever_streamed_ = true;
  // The next wedge check needs a whole keyframe after this frame.
  keyframe_s_ = -1.0;
  sps_ = pps_ = false;
  const bool resized = width_ != 0 && (w != width_ || h != height_);
  if (resized) {
    ++res_changes_;
    char b[96];
    std::snprintf(b, sizeof b, "resolution change %dx%d -> %dx%d", width_, height_, w, h);
    go(StreamState::kResolutionChange, b);
  }
  width_ = w;
  height_ = h;
  if (!refused.empty()) {
    ++refused_;
    if (resized || state_ != StreamState::kResolutionChange) {
      char b[64];
      std::snprintf(b, sizeof b, "%dx%d frames not published: ", w, h);
      go(StreamState::kResolutionChange, b + refused);
    }
    return;
  }
  ++published_;
  if (state_ != StreamState::kStreaming || resized) {
    char b[96];
    std::snprintf(b, sizeof b, "streaming %dx%d", w, h);
    go(StreamState::kStreaming, b);
  }
}

void StreamMonitor::on_decoder_started(double now_s) {
  running_ = true;
  replace_ = false;
  ++starts_;
  last_start_s_ = now_s;
  keyframe_s_ = -1.0;
  sps_ = pps_ = false;
  const bool packets = last_packet_s_ >= 0 && now_s - last_packet_s_ <= p_.stream_timeout_s;
  if (state_ == StreamState::kReconnecting)
    go(packets ? StreamState::kWaitingKeyframe
               : (ever_streamed_ ? StreamState::kStopped : StreamState::kNoStream),
       packets ? "decoder restarted; waiting for SPS/PPS and a keyframe" : "decoder restarted; no packets");
}

void StreamMonitor::on_decoder_exited(double /*now_s*/, const std::string& how) {
  running_ = false;
  go(StreamState::kReconnecting, "decoder exited (" + how + "); restarting");
}

bool StreamMonitor::tick(double now_s) {
  const bool packets = last_packet_s_ >= 0 && now_s - last_packet_s_ <= p_.stream_timeout_s;
  const bool frames = last_frame_s_ >= 0 && now_s - last_frame_s_ <= p_.frame_timeout_s;
  if (!packets) {
    if (state_ == StreamState::kStreaming || state_ == StreamState::kWaitingKeyframe ||
        state_ == StreamState::kResolutionChange) {
      if (ever_streamed_)
        go(StreamState::kStopped, "stream stopped: no packet for " + seconds(p_.stream_timeout_s));
      else
        go(StreamState::kNoStream, "no stream: no packet for " + seconds(p_.stream_timeout_s));
    }
  } else if ((state_ == StreamState::kStreaming || state_ == StreamState::kResolutionChange) && !frames) {
    go(StreamState::kWaitingKeyframe, "packets arrive but nothing decoded for " +
                                          seconds(p_.frame_timeout_s) + ": waiting for the next keyframe");
  }
  // A decoder that has had a whole keyframe for decode_timeout_s and produced nothing since
  // is wedged: replace it.
  if (running_ && !replace_ && keyframe_s_ >= 0 && now_s - keyframe_s_ > p_.decode_timeout_s) {
    replace_ = true;
    go(StreamState::kReconnecting, "a keyframe arrived " + seconds(now_s - keyframe_s_) +
                                       " ago and nothing was decoded: restarting the decoder");
  }
  if (replace_ && now_s - last_start_s_ >= p_.restart_backoff_s) {
    running_ = false;
    return true;
  }
  if (!running_ && !replace_ && now_s - last_start_s_ >= p_.restart_backoff_s) return true;
  return false;
}

}  // namespace cohelm::camera_source
