#include "services/camera_source/camera_source_node.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/typed.hpp"
#include "services/camera_source/core/calibration.hpp"
#include "services/camera_source/core/frame_pipe.hpp"
#include "services/camera_source/core/rtp.hpp"

namespace cohelm::camera_source {

void describe(config::Binder& b, Config& c) {
  b.text("stream.host", c.host, "IPv4 address to bind the stream's UDP port on (0.0.0.0: every interface)");
  b.integer("stream.port", c.port, 1, 65535, "1",
            "UDP port of the H.264 RTP stream (BlueOS: 5600 + camera index)");
  b.integer("stream.payload_type", c.payload_type, 96, 127, "1",
            "RTP payload type of the stream (BlueOS: 96)");
  b.integer("stream.jitter_latency_ms", c.jitter_latency_ms, 0, 2000, "ms",
            "rtpjitterbuffer latency of the decoder (reordering window)");
  b.integer("stream.receive_buffer_kb", c.receive_buffer_kb, 64, 65536, "KiB",
            "UDP receive buffer asked for (the kernel caps it at net.core.rmem_max)");
  b.num("stream.timeout_s", c.monitor.stream_timeout_s, 0.2, 60.0, "s",
        "no packet for this long: NO_STREAM (before the first frame) or STOPPED");
  b.num("stream.frame_timeout_s", c.monitor.frame_timeout_s, 0.1, 60.0, "s",
        "streaming, packets arrive, no frame decoded for this long: WAITING_KEYFRAME");
  b.num(
      "stream.decode_timeout_s", c.monitor.decode_timeout_s, 0.5, 60.0, "s",
      "a whole keyframe (SPS, PPS, IDR) arrived this long ago and nothing was decoded: restart the decoder");
  b.num("stream.restart_backoff_s", c.monitor.restart_backoff_s, 0.1, 60.0, "s",
        "at least this long between decoder starts");
  b.text("camera.calibration", c.calibration,
         "calibration file: a name in deploy/camera/ (bluerov2_lowlight, ardusub_sim) or a path");
  b.integer("camera.jpeg_quality", c.jpeg_quality, 1, 100, "1", "JPEG quality of camera/image");
  b.num("camera.max_rate_hz", c.max_rate_hz, 1.0, 120.0, "Hz",
        "camera/image at most this often (extra frames dropped)");
  b.num("rates.status_period_s", c.status_period_s, 0.1, 60.0, "s",
        "camera/status period (plus one at every change)");
  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

namespace {

namespace fs = std::filesystem;
using Image = cohelm_camera_CameraImage;
using Status = cohelm_camera_CameraStatus;

double mono_s() { return runtime::mono_s(); }

Calibration load_calibration(const std::string& name) {
  std::string searched;
  const std::string path = config::find_deploy_file("camera", name, searched);
  if (path.empty())
    throw config::ConfigError("camera.calibration: " + name + ": no such file (searched: " + searched + ")");
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    return parse_calibration(ss.str(), path);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(std::string("camera.calibration: ") + e.what());
  }
}

int bind_udp(const std::string& host, int port, int rcvbuf_bytes) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    throw config::ConfigError("stream.host: " + host + ": not an IPv4 address");
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd);
    throw config::ConfigError("stream.port: cannot bind " + host + ":" + std::to_string(port) + ": " +
                              std::strerror(e));
  }
  return fd;
}

// A free loopback UDP port for the decoder (asked of the kernel, then released).
int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t l = sizeof a;
  int port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &l) == 0)
    port = ntohs(a.sin_port);
  if (fd >= 0) ::close(fd);
  return port;
}

std::string decoder_path() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("camera_decoder") : (exe.parent_path() / "camera_decoder").string();
}

std::string describe_exit(int st) {
  if (WIFEXITED(st)) return "exit status " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) return std::string("signal ") + strsignal(WTERMSIG(st));
  return "status " + std::to_string(st);
}

template <std::size_t N>
void set_text(char (&dst)[N], const std::string& s) {
  const std::size_t n = std::min(s.size(), N - 1);
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
}

class Decoder {
 public:
  Decoder(const Config& cfg, spdlog::logger& log) : cfg_(cfg), log_(log), path_(decoder_path()) {}
  ~Decoder() { stop(); }

  bool running() const { return pid_ > 0; }
  int fd() const { return fd_; }
  int port() const { return port_; }

  bool start() {
    stop();
    port_ = free_loopback_port();
    int p[2];
    if (port_ == 0 || ::pipe2(p, O_CLOEXEC) != 0) {
      log_.error("decoder: no loopback port or pipe: {}", std::strerror(errno));
      return false;
    }
    const std::string port_s = std::to_string(port_), pt = std::to_string(cfg_.payload_type),
                      lat = std::to_string(cfg_.jitter_latency_ms);
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(p[0]);
      ::close(p[1]);
      log_.error("decoder: fork: {}", std::strerror(errno));
      return false;
    }
    if (pid == 0) {
      ::dup2(p[1], 1);
      const char* argv[] = {path_.c_str(), "--port",       port_s.c_str(), "--payload-type",
                            pt.c_str(),    "--latency-ms", lat.c_str(),    nullptr};
      ::execv(path_.c_str(), const_cast<char* const*>(argv));
      std::fprintf(stderr, "camera_source: cannot run %s: %s\n", path_.c_str(), std::strerror(errno));
      ::_exit(127);
    }
    ::close(p[1]);
    fd_ = p[0];
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
    ::fcntl(fd_, F_SETPIPE_SZ, 1 << 20);
    pid_ = pid;
    frames_.reset();
    log_.info("decoder: started {} (pid {}) on 127.0.0.1:{}", path_, pid_, port_);
    return true;
  }

  // Kills and reaps the decoder (a deliberate stop).
  void stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      pid_ = -1;
    }
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  // Reads what is in the pipe. Returns false when the decoder has gone (how says why).
  bool read_frames(std::string& how) {
    std::array<std::uint8_t, 1 << 16> buf{};
    for (int i = 0; i < 64; ++i) {
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      if (n > 0) {
        frames_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)));
        if (!frames_.error().empty()) {
          how = frames_.error();
          stop();
          return false;
        }
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
      // EOF: the decoder exited.
      int st = 0;
      ::waitpid(pid_, &st, 0);
      how = describe_exit(st);
      pid_ = -1;
      ::close(fd_);
      fd_ = -1;
      return false;
    }
    return true;
  }

  FrameAssembler& frames() { return frames_; }

 private:
  const Config& cfg_;
  spdlog::logger& log_;
  std::string path_;
  pid_t pid_{-1};
  int fd_{-1};
  int port_{0};
  FrameAssembler frames_;
};

class Node {
 public:
  Node(runtime::Context& ctx, const Config& cfg, Calibration cal)
      : ctx_(ctx),
        cfg_(cfg),
        cal_(std::move(cal)),
        monitor_(cfg.monitor),
        decoder_(cfg, ctx.log()),
        image_w_(ctx.participant(), cfg.topics.camera_image,
                 dds::topics::find(dds::topics::kCameraImage)->profile, cfg.qos),
        status_w_(ctx.participant(), cfg.topics.camera_status,
                  dds::topics::find(dds::topics::kCameraStatus)->profile, cfg.qos) {
    sock_ = bind_udp(cfg.host, cfg.port, cfg.receive_buffer_kb * 1024);
    out_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  }
  ~Node() {
    decoder_.stop();
    if (sock_ >= 0) ::close(sock_);
    if (out_ >= 0) ::close(out_);
  }

  int run() {
    ctx_.log().info(
        "listening for H.264 RTP (payload {}) on {}:{}; calibration '{}' {}x{} fx {:.2f} fy {:.2f}{}; "
        "frames are stamped at their arrival (decoder output): the capture time is unknown",
        cfg_.payload_type, cfg_.host, cfg_.port, cal_.name, cal_.model.width_px, cal_.model.height_px,
        cal_.model.fx_px, cal_.model.fy_px, cal_.has_distortion() ? ", undistorted" : "");
    publish_status(mono_s());
    ctx_.ready();
    double next_status = mono_s() + cfg_.status_period_s;
    while (!ctx_.stopping()) {
      std::array<pollfd, 2> pf{pollfd{sock_, POLLIN, 0}, pollfd{decoder_.fd(), POLLIN, 0}};
      const nfds_t nfds = decoder_.running() ? 2 : 1;
      ::poll(pf.data(), nfds, 20);
      const double now = mono_s();
      if (pf[0].revents & POLLIN) relay(now);
      if (nfds == 2 && (pf[1].revents & (POLLIN | POLLHUP | POLLERR))) {
        std::string how;
        if (!decoder_.read_frames(how)) monitor_.on_decoder_exited(now, how);
        publish_frames(now);
      }
      if (monitor_.tick(now)) {
        decoder_.stop();
        if (decoder_.start()) monitor_.on_decoder_started(now);
      }
      bool changed = false;
      for (const Transition& t : monitor_.take_transitions()) {
        changed = true;
        if (t.state == StreamState::kStreaming)
          ctx_.log().info("stream: {} ({})", to_string(t.state), t.text);
        else
          ctx_.log().warn("stream: {} ({})", to_string(t.state), t.text);
      }
      if (monitor_.bad_packets() != logged_bad_ && now - last_bad_log_ >= 2.0) {
        ctx_.log().warn(
            "stream: {} datagrams dropped as not our H.264 RTP ({} since the last line; last: {})",
            monitor_.bad_packets(), monitor_.bad_packets() - logged_bad_, monitor_.last_bad_reason());
        logged_bad_ = monitor_.bad_packets();
        last_bad_log_ = now;
      }
      if (changed || now >= next_status) {
        publish_status(now);
        if (now >= next_status) next_status = std::max(next_status + cfg_.status_period_s, now);
      }
    }
    ctx_.log().info(
        "stopping: {} frames decoded, {} published, {} dropped (rate limit or a slow reader), {} packets, {} "
        "bad, {} decoder restarts",
        monitor_.frames(), published_, dropped_, monitor_.packets(), monitor_.bad_packets(),
        monitor_.decoder_restarts());
    if (!lag_ms_.empty()) {
      std::sort(lag_ms_.begin(), lag_ms_.end());
      const auto q = [&](double f) {
        return lag_ms_[static_cast<std::size_t>(f * static_cast<double>(lag_ms_.size() - 1))];
      };
      ctx_.log().info(
          "decoder lag (last packet of a frame relayed -> frame decoded), {} frames: p50 {:.2f} ms, p90 "
          "{:.2f} ms, "
          "p99 {:.2f} ms, max {:.2f} ms",
          lag_ms_.size(), q(0.5), q(0.9), q(0.99), lag_ms_.back());
    }
    return 0;
  }

 private:
  void relay(double now) {
    std::array<std::uint8_t, 2048> buf{};
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(static_cast<std::uint16_t>(decoder_.port()));
    // At most 512 datagrams per turn, so a flood cannot starve the frames.
    for (int i = 0; i < 512; ++i) {
      const ssize_t n = ::recv(sock_, buf.data(), buf.size(), 0);
      if (n < 0) return;
      const RtpInfo r = inspect_rtp(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)),
                                    static_cast<std::uint8_t>(cfg_.payload_type));
      if (monitor_.on_datagram(now, r) && decoder_.running()) {
        ::sendto(out_, buf.data(), static_cast<std::size_t>(n), 0, reinterpret_cast<const sockaddr*>(&to),
                 sizeof to);
        if (r.marker) last_marker_ns_ = dds::now_ns();  // the last packet of a frame went to the decoder
      }
    }
  }

  void publish_frames(double now) {
    FrameAssembler& fa = decoder_.frames();
    dropped_ += fa.drop_all_but_newest();
    FrameHeader h;
    if (!fa.take(h, bgr_)) return;
    const int w = static_cast<int>(h.width), ht = static_cast<int>(h.height);
    if (w != cached_w_ || ht != cached_h_) fit_calibration(w, ht);
    monitor_.on_frame(now, w, ht, fitted_ ? std::string() : refuse_why_);
    if (!fitted_) return;
    // A token bucket: max_rate_hz on average, a frame that comes early after a late one passes.
    tokens_ = std::min(2.0, tokens_ + (now - last_publish_s_) * cfg_.max_rate_hz);
    last_publish_s_ = now;
    if (tokens_ < 1.0) {
      ++dropped_;
      return;
    }
    tokens_ -= 1.0;
    cv::Mat img(ht, w, CV_8UC3, bgr_.data());
    if (!map1_.empty()) {
      cv::remap(img, undistorted_, map1_, map2_, cv::INTER_LINEAR);
      img = undistorted_;
    }
    if (!cv::imencode(".jpg", img, jpeg_, {cv::IMWRITE_JPEG_QUALITY, cfg_.jpeg_quality})) {
      ++encode_errors_;
      return;
    }
    // Decoder lag: the frame's last packet relayed -> the frame out of the decoder (assumes
    // the decoder is not a whole frame behind; logged at the end as a figure).
    if (last_marker_ns_ > 0 && h.stamp_ns >= last_marker_ns_) {
      const double ms = static_cast<double>(h.stamp_ns - last_marker_ns_) * 1e-6;
      if (lag_ms_.size() < 100000) lag_ms_.push_back(ms);
    }
    const geometry::CameraModel& m = fit_.model;
    Image im{};
    im.stamp_ns = h.stamp_ns;
    im.seq = seq_++;
    im.intrinsics_id = geometry::intrinsics_id(m);
    im.encoding = cohelm_camera_ENCODING_JPEG;
    im.width = static_cast<std::uint16_t>(w);
    im.height = static_cast<std::uint16_t>(ht);
    im.fx_px = m.fx_px;
    im.fy_px = m.fy_px;
    im.cx_px = m.cx_px;
    im.cy_px = m.cy_px;
    im.offset_xi_m = m.offset_body_m.x;
    im.offset_eta_m = m.offset_body_m.y;
    im.data._buffer = jpeg_.data();
    im.data._length = im.data._maximum = static_cast<std::uint32_t>(jpeg_.size());
    im.data._release = false;
    if (image_w_.write(im)) {
      ++published_;
      ++published_window_;
    }
  }

  void fit_calibration(int w, int h) {
    cached_w_ = w;
    cached_h_ = h;
    map1_.release();
    map2_.release();
    const auto f = for_frame_size(cal_, w, h);
    fitted_ = f.has_value();
    if (!fitted_) {
      refuse_why_ = "the calibration is for " + std::to_string(cal_.model.width_px) + "x" +
                    std::to_string(cal_.model.height_px) + ", another aspect ratio";
      return;
    }
    fit_ = *f;
    if (fit_.has_distortion()) {
      const cv::Matx33d k(fit_.model.fx_px, 0, fit_.model.cx_px, 0, fit_.model.fy_px, fit_.model.cy_px, 0, 0,
                          1);
      const std::vector<double> d(fit_.distortion.begin(), fit_.distortion.end());
      cv::initUndistortRectifyMap(k, d, cv::Mat(), k, cv::Size(w, h), CV_16SC2, map1_, map2_);
    }
  }

  void publish_status(double now) {
    Status s{};
    s.stamp_ns = dds::now_ns();
    s.state = static_cast<cohelm_camera_StreamState>(monitor_.state());
    s.stamp_is_arrival = true;
    s.width = static_cast<std::uint16_t>(monitor_.width());
    s.height = static_cast<std::uint16_t>(monitor_.height());
    const double window = now - window_start_s_;
    s.frame_rate_hz = window > 0.05 ? static_cast<double>(published_window_) / window : 0.0;
    window_start_s_ = now;
    published_window_ = 0;
    s.since_last_frame_s = monitor_.since_last_frame_s(now);
    s.frames = published_;
    s.packets = monitor_.packets();
    s.bad_packets = monitor_.bad_packets();
    s.decoder_restarts = monitor_.decoder_restarts();
    s.resolution_changes = monitor_.resolution_changes();
    set_text(s.detail, monitor_.last_text());
    status_w_.write(s);
  }

  runtime::Context& ctx_;
  const Config& cfg_;
  Calibration cal_;
  StreamMonitor monitor_;
  Decoder decoder_;
  dds::Writer<Image> image_w_;
  dds::Writer<Status> status_w_;
  int sock_{-1};
  int out_{-1};
  std::vector<std::uint8_t> bgr_, jpeg_;
  cv::Mat map1_, map2_, undistorted_;
  Calibration fit_;
  bool fitted_{false};
  std::string refuse_why_;
  int cached_w_{0}, cached_h_{0};
  std::uint32_t seq_{0};
  std::uint64_t published_{0}, published_window_{0}, dropped_{0}, encode_errors_{0};
  std::uint64_t logged_bad_{0};
  double last_bad_log_{-1e9};
  double last_publish_s_{0.0};
  double tokens_{2.0};
  std::int64_t last_marker_ns_{0};
  std::vector<double> lag_ms_;
  double window_start_s_{0.0};
};

}  // namespace

int run(runtime::Context& ctx, const Config& cfg) {
  Calibration cal = load_calibration(cfg.calibration);
  Node node(ctx, cfg, std::move(cal));
  return node.run();
}

}  // namespace cohelm::camera_source
