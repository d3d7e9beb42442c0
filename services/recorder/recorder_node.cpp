#include "services/recorder/recorder_node.hpp"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "common/dds/csv.hpp"
#include "common/dds/json.hpp"
#include "common/dds/typed.hpp"
#include "services/recorder/core/layout.hpp"
#include "services/recorder/core/mcap_reader.hpp"
#include "services/recorder/core/mcap_writer.hpp"

#ifndef COHELM_VERSION
#define COHELM_VERSION "unknown"
#endif

namespace cohelm::recorder {

void describe(config::Binder& b, Config& c) {
  b.text("record.output_dir", c.output_dir, "parent folder of recordings made without --out");
  b.num("record.flush_period_s", c.flush_period_s, 0.05, 1.0, "s",
        "files are flushed at least this often, so a crash loses at most this much");
  b.flag("record.fsync", c.fsync, "also fdatasync on every flush, so a power loss loses at most a period");
  b.integer("record.camera_every_n", c.camera_every_n, 0, 1000, "1",
            "keep every n-th camera frame as a file (0: none, 1: all); every frame's metadata is kept");
  b.flag("record.mcap", c.mcap,
         "also write recording.mcap: every sample as received (CDR), one chunk per flush, for Foxglove");
  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

namespace {

namespace fs = std::filesystem;
using Cam = cohelm_camera_CameraImage;
// Samples each reader keeps between drains: the loop drains at least twice per flush period,
// so this covers 100 Hz topics with room to spare.
constexpr int32_t kReaderDepth = 256;

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_atomically(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
  }
  fs::rename(tmp, p);
}

// CPU time of this thread, for the per-format cost in meta.json (same run, same samples).
int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Where the recorder's CPU goes: taking and deserializing samples, the CSV+JPEG files, MCAP.
struct CpuUse {
  int64_t take_ns{0};
  int64_t csv_ns{0};
  int64_t mcap_ns{0};
  uint64_t csv_bytes{0};  // CSV rows and frame files written
};

// recording.mcap: the pure writer plus the file it fills. Chunks are closed at every flush
// and only whole chunks reach the file, so a SIGKILL loses at most one flush period and the
// file stays readable up to its last complete chunk.
class McapFile {
 public:
  explicit McapFile(const fs::path& p) : w_("", std::string("cohelm recorder ") + COHELM_VERSION) {
    f_ = std::fopen(p.c_str(), "wb");
    if (f_ == nullptr) throw std::runtime_error("cannot write " + p.string());
  }
  ~McapFile() {
    if (f_ != nullptr) std::fclose(f_);
  }
  McapFile(const McapFile&) = delete;
  McapFile& operator=(const McapFile&) = delete;
  mcap::Writer& writer() { return w_; }
  /// Closes the open chunk and writes everything pending; finish also writes the summary.
  void flush(bool sync, bool finish) {
    if (finish)
      w_.finish();
    else
      w_.close_chunk();
    std::string& out = w_.pending();
    if (!out.empty() && std::fwrite(out.data(), 1, out.size(), f_) != out.size()) ++errors_;
    bytes_ += out.size();
    out.clear();
    if (std::fflush(f_) != 0) ++errors_;
    if (sync) fdatasync(fileno(f_));
  }
  uint64_t errors() const { return errors_; }
  uint64_t bytes() const { return bytes_; }

 private:
  uint64_t bytes_{0};
  mcap::Writer w_;
  FILE* f_{nullptr};
  uint64_t errors_{0};
};

class LogBase {
 public:
  virtual ~LogBase() = default;
  virtual dds_entity_t condition() const = 0;
  virtual void drain() = 0;
  virtual void flush(bool sync) = 0;
  virtual uint64_t count() const = 0;
  virtual uint64_t errors() const = 0;
  virtual const std::string& topic() const = 0;
  virtual nlohmann::ordered_json last_json() const = 0;
};

template <class T>
class TopicLog final : public LogBase {
 public:
  TopicLog(const dds::Participant& pp, const std::string& topic, dds::Profile prof, const Config& cfg,
           const fs::path& dir, McapFile* mcap, CpuUse* cpu)
      : cpu_(cpu),
        reader_(pp, topic, prof, cfg.qos, true, kReaderDepth),
        topic_(topic),
        dir_(dir),
        every_n_(cfg.camera_every_n),
        mcap_(mcap) {
    if (mcap_ != nullptr) {
      // Schema: the IDL text of the type's file (from the IDL at build time); messages: the
      // serialized samples as received, encapsulation header included.
      auto& w = mcap_->writer();
      const uint16_t schema = w.add_schema(std::string(msgs::Reflect<T>::type_name), "omgidl",
                                           std::string(msgs::Reflect<T>::idl));
      channel_ = w.add_channel(schema, topic, "cdr", {{"qos_profile", std::string(dds::profile_name(prof))}});
    }
    file_ = std::fopen((dir / csv_name(topic)).c_str(), "w");
    if (file_ == nullptr) throw std::runtime_error("cannot write " + (dir / csv_name(topic)).string());
    header_ = dds::csv::header<T>();
    std::string line = "recv_ns";
    for (const auto& h : header_) line += "," + h;
    line += ",src_ns";  // the writer's source timestamp (DDS), last so older readers still parse
    if constexpr (std::is_same_v<T, Cam>) {
      data_col_ =
          static_cast<std::size_t>(std::find(header_.begin(), header_.end(), "data") - header_.begin());
      fs::create_directories(dir / "camera_image");
    }
    std::fprintf(file_, "%s\n", line.c_str());
  }
  ~TopicLog() override {
    if (file_ != nullptr) std::fclose(file_);
  }
  dds_entity_t condition() const override { return reader_.data_condition(); }
  void drain() override {
    // Serialized samples (Cyclone's serdata), so that MCAP gets the bytes that came off the
    // wire; the CSV row comes from the same sample deserialized.
    constexpr uint32_t kBatch = 16;
    for (;;) {
      ddsi_serdata* sd[kBatch] = {};
      dds_sample_info_t si[kBatch];
      const dds_return_t n = dds_takecdr(reader_.handle(), sd, kBatch, si, DDS_ANY_STATE);
      if (n <= 0) {
        if (n < 0) ++errors_;
        break;
      }
      for (int i = 0; i < n; ++i) {
        if (si[i].valid_data) {
          const int64_t recv = dds::now_ns();
          dds::Owned<T> v;
          if (ddsi_serdata_to_sample(sd[i], &v.get(), nullptr, nullptr)) {
            const int64_t t1 = thread_cpu_ns();
            write(v.get(), recv, si[i].source_timestamp);
            const int64_t t2 = thread_cpu_ns();
            if (mcap_ != nullptr) to_mcap(*sd[i], v.get(), recv);
            cpu_->csv_ns += t2 - t1;
            cpu_->mcap_ns += thread_cpu_ns() - t2;
          } else {
            ++errors_;
          }
        }
        ddsi_serdata_unref(sd[i]);
      }
      if (static_cast<uint32_t>(n) < kBatch) break;
    }
  }
  void flush(bool sync) override {
    const int64_t t0 = thread_cpu_ns();
    std::fflush(file_);
    cpu_->csv_ns += thread_cpu_ns() - t0;
    if (sync) fdatasync(fileno(file_));
  }
  uint64_t count() const override { return count_; }
  uint64_t errors() const override { return errors_; }
  const std::string& topic() const override { return topic_; }
  nlohmann::ordered_json last_json() const override { return last_; }

 private:
  void to_mcap(const ddsi_serdata& sd, const T& s, int64_t recv) {
    const uint32_t size = ddsi_serdata_size(&sd);
    bytes_.resize(size);
    ddsi_serdata_to_ser(&sd, 0, size, bytes_.data());
    mcap_->writer().add_message(channel_, ++mcap_seq_, static_cast<uint64_t>(recv),
                                static_cast<uint64_t>(std::max<int64_t>(s.stamp_ns, 0)), bytes_.data(),
                                bytes_.size());
  }

  void write(const T& s, int64_t recv, int64_t src) {
    std::vector<std::string> cells;
    if constexpr (std::is_same_v<T, Cam>) {
      // Frames go to their own files; the row keeps the metadata and the file name.
      std::string name;
      if (keep_frame(count_, every_n_)) {
        name = frame_name(s.seq, s.encoding == cohelm_camera_ENCODING_JPEG);
        if (FILE* f = std::fopen((dir_ / name).c_str(), "wb")) {
          if (std::fwrite(s.data._buffer, 1, s.data._length, f) != s.data._length) ++errors_;
          cpu_->csv_bytes += s.data._length;
          std::fclose(f);
        } else {
          ++errors_;
          name.clear();
        }
      }
      Cam meta = s;
      meta.data._length = 0;
      meta.data._buffer = nullptr;
      cells = dds::csv::row(meta);
      cells[data_col_] = name;
    } else {
      cells = dds::csv::row(s);
      if constexpr (std::is_same_v<T, cohelm_mission_PathMap>) last_ = dds::to_json(s);
    }
    std::string line = std::to_string(recv);
    for (const auto& c : cells) {
      line += ',';
      line += c;
    }
    line += ',';
    line += std::to_string(src);
    line += '\n';
    if (std::fputs(line.c_str(), file_) < 0) ++errors_;
    cpu_->csv_bytes += line.size();
    ++count_;
  }

  CpuUse* cpu_;
  dds::Reader<T> reader_;
  std::string topic_;
  fs::path dir_;
  int every_n_;
  McapFile* mcap_;
  uint16_t channel_{0};
  uint32_t mcap_seq_{0};
  std::vector<unsigned char> bytes_;
  FILE* file_{nullptr};
  std::vector<std::string> header_;
  std::size_t data_col_{0};
  uint64_t count_{0};
  uint64_t errors_{0};
  nlohmann::ordered_json last_;
};

// The factory of Impl<T> for the topic type T named type_name (nullptr if none): one switch
// over every topic type for the logs and both kinds of replay stream.
template <class Base, template <class> class Impl, class... Args>
auto typed_factory(std::string_view type_name) -> std::unique_ptr<Base> (*)(Args...) {
#define COHELM_TYPED_FACTORY(T)                 \
  if (msgs::Reflect<T>::type_name == type_name) \
    return [](Args... a) -> std::unique_ptr<Base> { return std::make_unique<Impl<T>>(a...); };
  COHELM_FOR_EACH_TOPIC_TYPE(COHELM_TYPED_FACTORY)
#undef COHELM_TYPED_FACTORY
  return nullptr;
}

nlohmann::ordered_json base_meta(const Config& cfg, const Options& o) {
  nlohmann::ordered_json m;
  m["version"] = COHELM_VERSION;
  m["started_unix_ns"] = dds::now_ns();
  nlohmann::ordered_json ann = nlohmann::ordered_json::object();
  for (const std::string& kv : o.meta) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw config::ConfigError("--meta " + kv + ": expected KEY=VALUE");
    ann[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  m["annotations"] = ann;
  nlohmann::ordered_json configs = nlohmann::ordered_json::object();
  for (const std::string& kv : o.meta_configs) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw config::ConfigError("--meta-config " + kv + ": expected NAME=PATH");
    const fs::path p = kv.substr(eq + 1);
    if (!fs::exists(p)) throw config::ConfigError("--meta-config " + kv + ": no such file");
    configs[kv.substr(0, eq)] = {{"path", p.string()}, {"yaml", read_text(p)}};
  }
  m["configs"] = configs;
  m["recorder"] = {
      {"flush_period_s", cfg.flush_period_s}, {"camera_every_n", cfg.camera_every_n}, {"mcap", cfg.mcap}};
  return m;
}

}  // namespace

int run_record(runtime::Context& ctx, const Config& cfg, const Options& o) {
  const fs::path dir = o.out.empty() ? fs::path(cfg.output_dir) / stamp_dir_name(dds::now_ns() / 1000000000LL)
                                     : fs::path(o.out);
  fs::create_directories(dir);
  nlohmann::ordered_json meta = base_meta(cfg, o);
  CpuUse cpu;
  std::unique_ptr<McapFile> mcap;
  if (cfg.mcap) mcap = std::make_unique<McapFile>(dir / kMcapName);
  std::vector<std::unique_ptr<LogBase>> logs;
  std::size_t n = 0;
  const dds::topics::Info* all = dds::topics::all(n);
  dds::WaitSet ws(ctx.participant());
  ws.attach(ctx.stop_condition(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string topic = dds::topics::configured(cfg.topics, all[i].name);
    auto f = typed_factory<LogBase, TopicLog, const dds::Participant&, const std::string&, dds::Profile,
                           const Config&, const fs::path&, McapFile*, CpuUse*>(all[i].type_name);
    if (f == nullptr) throw std::logic_error("no reflected type for " + std::string(all[i].type_name));
    logs.push_back(f(ctx.participant(), topic, all[i].profile, cfg, dir, mcap.get(), &cpu));
    ws.attach(logs.back()->condition(), static_cast<dds_attach_t>(i + 1));
  }
  write_atomically(dir / "meta.json", meta.dump(2));
  if (mcap) mcap->flush(false, false);  // header, schemas and channels on disk at once
  ctx.log().info("recording {} topics into {}", logs.size(), dir.string());
  ctx.ready();

  FlushClock flush(cfg.flush_period_s);
  while (!ctx.stopping()) {
    // Wake at least twice per flush period so that flushing does not wait for data.
    ws.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(cfg.flush_period_s / 2)));
    for (auto& l : logs) l->drain();
    if (flush.due(runtime::mono_s())) {
      for (auto& l : logs) l->flush(cfg.fsync);
      const int64_t t0 = thread_cpu_ns();
      if (mcap) mcap->flush(cfg.fsync, false);
      cpu.mcap_ns += thread_cpu_ns() - t0;
    }
  }
  for (auto& l : logs) {
    l->drain();
    l->flush(true);
  }
  if (mcap) mcap->flush(true, true);
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  uint64_t errors = 0;
  for (auto& l : logs) {
    counts[l->topic()] = l->count();
    errors += l->errors();
    if (l->topic() == dds::topics::configured(cfg.topics, dds::topics::kMissionPath) &&
        !l->last_json().is_null())
      meta["scenario"] = l->last_json();
  }
  if (mcap) {
    errors += mcap->errors();
    meta["mcap"] = {{"file", kMcapName},
                    {"messages", mcap->writer().message_count()},
                    {"chunks", mcap->writer().chunk_count()},
                    {"bytes", mcap->bytes()}};
  }
  // Thread CPU of the recording loop by part (the DDS receive threads are not in it; the rest
  // of the loop is taking and deserializing samples), and of the whole process.
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double process_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                           static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
  meta["cost"] = {{"process_cpu_s", process_s},
                  {"loop_cpu_s", static_cast<double>(thread_cpu_ns()) * 1e-9},
                  {"csv_jpeg_cpu_s", static_cast<double>(cpu.csv_ns) * 1e-9},
                  {"mcap_cpu_s", static_cast<double>(cpu.mcap_ns) * 1e-9},
                  {"csv_jpeg_bytes", cpu.csv_bytes}};
  meta["stopped_unix_ns"] = dds::now_ns();
  meta["samples"] = counts;
  meta["write_errors"] = errors;
  write_atomically(dir / "meta.json", meta.dump(2));
  ctx.log().info("recording closed: {} write errors", errors);
  return errors == 0 ? 0 : 1;
}

// ---------------------------------------------------------------- replay

namespace {

struct Event {
  int64_t recv_ns;
  std::size_t stream;
  std::size_t index;
};

class StreamBase {
 public:
  virtual ~StreamBase() = default;
  virtual std::size_t size() const = 0;
  virtual int64_t recv_ns(std::size_t i) const = 0;
  virtual bool publish(std::size_t i, int64_t now_ns) = 0;
  virtual const std::string& topic() const = 0;
};

// Shifts every int64 field named *stamp_ns by delta, so that replayed samples are as
// fresh relative to their publication as they were relative to their recording.
struct StampShift {
  int64_t delta;
  template <class F>
  void operator()(const char* name, F& f) {
    if constexpr (std::is_same_v<F, int64_t>) {
      const std::string_view n(name);
      if (n.size() >= 8 && n.substr(n.size() - 8) == "stamp_ns") f += delta;
    } else if constexpr (dds::Reflected<F>) {
      msgs::Reflect<F>::fields(f, *this);
    }
  }
};

// A recorded CDR sample (encapsulation header first) back into a T, with Cyclone's own
// stream code: dds_stream_normalize_data checks every length against the buffer (so a
// corrupt recording is refused, never read out of bounds) and byte-swaps when needed.
template <class T>
bool decode_cdr(const std::string& data, dds::Owned<T>& out) {
  if (data.size() < 4 || data[0] != 0) return false;
  const auto id = static_cast<unsigned char>(data[1]);
  uint32_t xcdr = 0;
  bool big_endian = false;
  switch (id) {
    case 0x00:
      xcdr = 1, big_endian = true;
      break;  // CDR_BE
    case 0x01:
      xcdr = 1;
      break;  // CDR_LE
    case 0x06:
    case 0x08:
    case 0x0a:
      xcdr = 2, big_endian = true;
      break;  // (D_/PL_)CDR2_BE
    case 0x07:
    case 0x09:
    case 0x0b:
      xcdr = 2;
      break;  // (D_/PL_)CDR2_LE
    default:
      return false;
  }
  std::vector<char> buf(data.begin() + 4, data.end());
  const uint32_t* ops = msgs::Reflect<T>::descriptor()->m_ops;
  uint32_t off = 0;
  const bool bswap = big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  if (dds_stream_normalize_data(buf.data(), &off, static_cast<uint32_t>(buf.size()), bswap, xcdr, ops) ==
      nullptr)
    return false;
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(buf.size()), buf.data(), xcdr);
  dds_stream_read(&is, reinterpret_cast<char*>(&out.get()), ops);
  dds_istream_fini(&is);
  return true;
}

template <class T>
class Stream final : public StreamBase {
 public:
  /// From recording.mcap: the messages of one channel (already selected by topic).
  Stream(const dds::Participant& pp, const std::string& topic, dds::Profile prof, const Config& cfg,
         const std::vector<const mcap::ReadMessage*>& msgs)
      : topic_(topic), writer_(pp, topic, prof, cfg.qos) {
    for (const mcap::ReadMessage* m : msgs) {
      Sample s;
      s.recv_ns = static_cast<int64_t>(m->log_time_ns);
      if (!decode_cdr(m->data, s.value))
        throw std::runtime_error(topic + ": message " + std::to_string(m->sequence) +
                                 " is not valid CDR of " + std::string(msgs::Reflect<T>::type_name));
      samples_.push_back(std::move(s));
    }
  }

  Stream(const dds::Participant& pp, const std::string& topic, dds::Profile prof, const Config& cfg,
         const fs::path& csv_path, const fs::path& dir)
      : topic_(topic), writer_(pp, topic, prof, cfg.qos) {
    std::ifstream f(csv_path);
    std::string line;
    std::getline(f, line);  // header
    std::vector<std::string> header;
    dds::csv::split(line, header);
    const std::vector<std::string> expect = dds::csv::header<T>();
    // recv_ns, the type's fields, then src_ns (recordings made before it lack the last one).
    // A recording from before fields were appended to an @appendable type has fewer field
    // columns: those fields replay at their defaults, as a DDS reader of the newer type
    // sees a sample of the older one.
    const bool with_src = header.size() >= 3 && header.back() == "src_ns";
    const auto fields_end = header.end() - (with_src ? 1 : 0);
    const std::size_t present =
        header.size() < 2 ? 0 : dds::csv::columns_recorded<T>({header.begin() + 1, fields_end});
    if (present == 0)
      throw std::runtime_error(csv_path.string() + ": columns do not match " +
                               std::string(msgs::Reflect<T>::type_name));
    std::size_t data_col = 0;
    if constexpr (std::is_same_v<T, Cam>)
      data_col =
          static_cast<std::size_t>(std::find(expect.begin(), expect.end(), "data") - expect.begin()) + 1;
    std::vector<std::string> cells;
    std::size_t lineno = 1;
    while (std::getline(f, line)) {
      ++lineno;
      if (line.empty()) continue;
      if (!dds::csv::split(line, cells) || cells.empty())
        throw std::runtime_error(csv_path.string() + ":" + std::to_string(lineno) + ": malformed row");
      std::string frame;
      if constexpr (std::is_same_v<T, Cam>) {
        frame = cells[data_col];
        cells[data_col] = "[]";
      }
      Sample s;
      s.recv_ns = std::stoll(cells[0]);
      if (with_src && cells.size() == present + 2) cells.pop_back();  // src_ns: not a field
      dds::csv::pad_row<T>(cells, 1, present);
      dds::csv::parse_row(cells, 1, s.value.get());
      if constexpr (std::is_same_v<T, Cam>) {
        if (frame.empty()) continue;  // this frame's bytes were not kept
        std::ifstream ff(dir / frame, std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(ff)), std::istreambuf_iterator<char>());
        auto& d = s.value->data;
        d._buffer = static_cast<uint8_t*>(dds_alloc(bytes.size() + 1));
        std::memcpy(d._buffer, bytes.data(), bytes.size());
        d._length = d._maximum = static_cast<uint32_t>(bytes.size());
        d._release = true;
      }
      samples_.push_back(std::move(s));
    }
  }
  std::size_t size() const override { return samples_.size(); }
  int64_t recv_ns(std::size_t i) const override { return samples_[i].recv_ns; }
  bool publish(std::size_t i, int64_t now_ns) override {
    Sample& s = samples_[i];
    StampShift shift{now_ns - s.recv_ns};
    msgs::Reflect<T>::fields(s.value.get(), shift);
    const bool okw = writer_.write(s.value.get());
    StampShift back{-(now_ns - s.recv_ns)};
    msgs::Reflect<T>::fields(s.value.get(), back);
    return okw;
  }
  const std::string& topic() const override { return topic_; }

 private:
  struct Sample {
    int64_t recv_ns{0};
    dds::Owned<T> value;
  };
  std::string topic_;
  dds::Writer<T> writer_;
  std::vector<Sample> samples_;
};

}  // namespace

int run_replay(runtime::Context& ctx, const Config& cfg, const Options& o) {
  const fs::path dir = o.replay;
  if (!fs::is_directory(dir)) throw config::ConfigError("--replay " + o.replay + ": not a folder");
  std::vector<std::unique_ptr<StreamBase>> streams;
  std::size_t n = 0;
  const dds::topics::Info* all = dds::topics::all(n);
  // recording.mcap when there is one (the samples exactly as received), unless --source csv.
  const bool use_mcap = o.source == "mcap" || (o.source == "auto" && fs::exists(dir / kMcapName));
  mcap::ReadResult rec;
  if (use_mcap) {
    std::ifstream f(dir / kMcapName, std::ios::binary);
    std::error_code ec;
    const auto size = fs::file_size(dir / kMcapName, ec);
    if (!f || ec) throw config::ConfigError("--replay " + o.replay + ": no readable " + kMcapName);
    std::string bytes(static_cast<std::size_t>(size), '\0');
    f.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    rec = mcap::read(bytes);
    if (!rec.complete)
      ctx.log().warn("{}: incomplete ({}); replaying what it holds", kMcapName,
                     rec.error.empty() ? "no footer" : rec.error);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string topic = dds::topics::configured(cfg.topics, all[i].name);
    if (!o.replay_topics.empty() &&
        std::find(o.replay_topics.begin(), o.replay_topics.end(), topic) == o.replay_topics.end())
      continue;
    if (use_mcap) {
      std::vector<const mcap::ReadMessage*> msgs;
      for (const auto& [id, ch] : rec.channels) {
        if (ch.topic != topic) continue;
        if (ch.schema_name != all[i].type_name || ch.message_encoding != "cdr")
          throw std::runtime_error(topic + ": recorded as " + ch.schema_name + "/" + ch.message_encoding +
                                   ", expected " + std::string(all[i].type_name) + "/cdr");
        for (const auto& m : rec.messages)
          if (m.channel_id == id) msgs.push_back(&m);
      }
      if (msgs.empty()) continue;
      streams.push_back(
          typed_factory<StreamBase, Stream, const dds::Participant&, const std::string&, dds::Profile,
                        const Config&, const std::vector<const mcap::ReadMessage*>&>(all[i].type_name)(
              ctx.participant(), topic, all[i].profile, cfg, msgs));
    } else {
      const fs::path csv = dir / csv_name(topic);
      if (!fs::exists(csv)) continue;
      streams.push_back(typed_factory<StreamBase, Stream, const dds::Participant&, const std::string&,
                                      dds::Profile, const Config&, const fs::path&, const fs::path&>(
          all[i].type_name)(ctx.participant(), topic, all[i].profile, cfg, csv, dir));
    }
    ctx.log().info("replay {} from {}: {} samples", topic, use_mcap ? kMcapName : "csv",
                   streams.back()->size());
    // No writer for a topic without samples: fewer endpoints to discover before the first one.
    if (streams.back()->size() == 0) streams.pop_back();
  }
  if (streams.empty()) throw config::ConfigError("--replay " + o.replay + ": no recorded topic to replay");
  std::vector<Event> events;
  for (std::size_t s = 0; s < streams.size(); ++s)
    for (std::size_t i = 0; i < streams[s]->size(); ++i) events.push_back({streams[s]->recv_ns(i), s, i});
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.recv_ns < b.recv_ns; });
  ctx.ready();
  // Every wait below is on the stop condition, so SIGTERM ends it at once (no polling).
  dds::WaitSet ws(ctx.participant());
  ws.attach(ctx.stop_condition(), 0);
  // Let readers discover the writers before the first sample.
  ws.wait(std::chrono::milliseconds(500));
  const int64_t t0_rec = events.empty() ? 0 : events.front().recv_ns;
  const int64_t t0 = runtime::mono_ns();
  uint64_t failed = 0;
  for (const Event& e : events) {
    if (ctx.stopping()) break;
    const auto due = t0 + static_cast<int64_t>(static_cast<double>(e.recv_ns - t0_rec) / o.rate_factor);
    for (int64_t left = due - runtime::mono_ns(); !ctx.stopping() && left > 0;
         left = due - runtime::mono_ns())
      ws.wait(std::chrono::nanoseconds(left));
    if (!streams[e.stream]->publish(e.index, dds::now_ns())) ++failed;
  }
  ctx.log().info("replayed {} samples ({} failed)", events.size(), failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace cohelm::recorder
