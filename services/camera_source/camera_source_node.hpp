// The camera_source node: BlueOS's H.264 RTP camera stream -> camera/image (JPEG, with the
// calibration's intrinsics) and camera/status. It runs on the surface next to vision (see
// README.md for why). One thread, never blocked: it owns the UDP port, inspects every
// datagram (core/rtp.hpp), relays the valid ones to a decoder process (camera_decoder,
// OpenCV + GStreamer, whose open/read may block for ever) over loopback, reads the decoded
// frames from its stdout (core/frame_pipe.hpp), and follows the stream's state
// (core/stream_monitor.hpp), restarting the decoder when it dies or wedges.
#pragma once

#include <string>

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/runtime/runtime.hpp"
#include "services/camera_source/core/stream_monitor.hpp"

namespace cohelm::camera_source {

struct Config {
  std::string host{"0.0.0.0"};                   ///< address to bind the stream's port on
  int port{5600};                                ///< BlueOS: 5600 + camera index
  int payload_type{96};                          ///< RTP payload type of the H.264 stream
  int jitter_latency_ms{50};                     ///< rtpjitterbuffer latency, ms
  int receive_buffer_kb{4096};                   ///< SO_RCVBUF asked for, KiB
  MonitorParams monitor{};                       ///< stream.*_timeout_s, stream.restart_backoff_s
  std::string calibration{"bluerov2_lowlight"};  ///< deploy/camera/<name>.yaml or a path
  int jpeg_quality{85};                          ///< 1..100
  double max_rate_hz{30.0};     ///< camera/image at most this often; extra frames are dropped
  double status_period_s{1.0};  ///< camera/status period (and one at every transition)
  dds::QosConfig qos{};
  dds::topics::Names topics{};
};

void describe(config::Binder& b, Config& c);

int run(runtime::Context& ctx, const Config& cfg);

}  // namespace cohelm::camera_source
