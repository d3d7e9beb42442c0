// libFuzzer entry: arbitrary bytes through the MAVLink parser (services/vehicle_io/core/
// mavlink). The first byte picks how the rest is cut into datagrams (chunk size 1..32, or
// one datagram); each chunk is fed and ends a datagram when the mode's top bit is set.
// Invariants, checked with __builtin_trap so that both libFuzzer and the g++ replay test
// catch them: the buffer never holds more than one frame plus one byte; nothing stays
// buffered after end_of_datagram; every frame is a known message with a payload no longer
// than its maximum, and re-encoding it and parsing again gives the same payload.
// Built by run_fuzz.sh with clang (-fsanitize=fuzzer,address) and, with g++, by the
// fuzz_mavlink_replay test.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "services/vehicle_io/core/mavlink/codec.hpp"

namespace {

namespace mav = cohelm::vehicle_io::mavlink;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

struct Reparse : mav::FrameSink {
  const mav::Frame* want{nullptr};
  int frames{0};
  void on_frame(const mav::Frame& f) override {
    ++frames;
    check(f.msgid == want->msgid && f.sysid == want->sysid && f.compid == want->compid && f.seq == want->seq);
    check(std::memcmp(f.payload.data(), want->payload.data(), mav::kMaxPayload) == 0);
  }
  void on_error(const mav::ParseFault&) override { check(false); }
};

struct Checker : mav::FrameSink {
  void on_frame(const mav::Frame& f) override {
    check(f.def != nullptr && f.def == mav::find_message(f.msgid));
    check(f.wire_len <= f.def->max_len);
    for (std::size_t i = f.def->max_len; i < mav::kMaxPayload; ++i) check(f.payload[i] == 0);
    std::array<std::uint8_t, mav::kMaxFrame> out{};
    const std::size_t n =
        mav::encode_v2({f.sysid, f.compid}, f.seq, f.msgid,
                       std::span<const std::uint8_t>(f.payload.data(), f.def->max_len), out);
    check(n > 0);
    mav::Parser again;
    Reparse r;
    r.want = &f;
    again.feed(std::span<const std::uint8_t>(out.data(), n), r);
    again.end_of_datagram(r);
    check(r.frames == 1);
  }
  void on_error(const mav::ParseFault& fault) override {
    check(static_cast<std::size_t>(fault.error) < mav::kParseErrorCount);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  const std::span<const std::uint8_t> body(data + 1, size - 1);
  const std::size_t chunk = (mode & 0x1F) == 0 ? body.size() + 1 : (mode & 0x1F);
  const bool datagrams = (mode & 0x80) != 0;
  mav::Parser parser;
  Checker sink;
  for (std::size_t i = 0; i < body.size(); i += chunk) {
    const std::size_t k = std::min(chunk, body.size() - i);
    parser.feed(body.subspan(i, k), sink);
    check(parser.buffered() <= mav::kMaxFrame + 1);
    if (datagrams) {
      parser.end_of_datagram(sink);
      check(parser.buffered() == 0);
    }
  }
  parser.end_of_datagram(sink);
  check(parser.buffered() == 0);
  return 0;
}
