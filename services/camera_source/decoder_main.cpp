// camera_decoder: the H.264 decoder process of camera_source. It receives the RTP stream
// that camera_source relays to 127.0.0.1:--port, decodes it with OpenCV's GStreamer backend
// and writes each frame to stdout (core/frame_pipe.hpp: header + BGR), stamped with
// CLOCK_REALTIME when it left the decoder. OpenCV's GStreamer open() and read() block
// while nothing decodable arrives, so they run here, in a process camera_source can kill at
// any time, and never in the node. Dies with its parent (PR_SET_PDEATHSIG) or when stdout
// closes. Exit status: 0 on EOF of the stream, 1 when the pipeline cannot be opened or
// stdout is gone, 2 on bad options.
//   camera_decoder --port P [--payload-type 96] [--latency-ms 50]
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "services/camera_source/core/frame_pipe.hpp"

namespace {

bool write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  ::signal(SIGPIPE, SIG_IGN);
  CLI::App app(
      "camera_decoder: H.264 RTP on 127.0.0.1:PORT -> BGR frames on stdout (camera_source's decoder)");
  int port = 0;
  int pt = 96;
  int latency_ms = 50;
  app.add_option("--port", port, "loopback UDP port to receive the relayed RTP on")
      ->required()
      ->check(CLI::Range(1, 65535));
  app.add_option("--payload-type", pt, "RTP payload type of the H.264 stream")->check(CLI::Range(96, 127));
  app.add_option("--latency-ms", latency_ms, "rtpjitterbuffer latency, ms")->check(CLI::Range(0, 2000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  // FIELD.md section 2's pipeline, on the relay's loopback port.
  const std::string pipeline =
      "udpsrc address=127.0.0.1 port=" + std::to_string(port) +
      " buffer-size=4194304 "
      "caps=\"application/x-rtp,media=video,clock-rate=90000,encoding-name=H264,payload=" +
      std::to_string(pt) + "\" ! rtpjitterbuffer latency=" + std::to_string(latency_ms) +
      " ! rtph264depay ! h264parse ! avdec_h264 ! videoconvert ! video/x-raw,format=BGR"
      " ! appsink drop=true max-buffers=1 sync=false";
  cv::VideoCapture cap;
  if (!cap.open(pipeline, cv::CAP_GSTREAMER)) {
    std::fprintf(stderr, "camera_decoder: OpenCV could not open the GStreamer pipeline: %s\n",
                 pipeline.c_str());
    return 1;
  }
  cv::Mat frame;
  std::uint8_t header[cohelm::camera_source::kFrameHeaderBytes];
  while (cap.read(frame)) {
    const std::int64_t stamp = realtime_ns();
    if (frame.empty() || frame.type() != CV_8UC3) continue;
    if (!frame.isContinuous()) frame = frame.clone();
    cohelm::camera_source::encode_header(
        {static_cast<std::uint32_t>(frame.cols), static_cast<std::uint32_t>(frame.rows), stamp}, header);
    if (!write_all(1, header, sizeof header) ||
        !write_all(1, frame.data, static_cast<std::size_t>(frame.total() * frame.elemSize())))
      return 1;
  }
  std::fprintf(stderr, "camera_decoder: end of stream\n");
  return 0;
}
