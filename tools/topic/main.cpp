// cohelm-topic: look at and drive the DDS bus, like `ros2 topic`.
//   list [--duration S]                        topics seen on the domain, with types and endpoints
//   echo TOPIC [--count N] [--json] [--timeout S]  print samples (every field)
//   hz TOPIC [--duration S]                    rate and period jitter, once a second
//   pub TOPIC --json '{...}' [--rate HZ] [--count N]  publish samples
// The type and QoS profile of a topic come from common/dds/topics.hpp; --type names the
// type for a renamed topic.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/json.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "common/runtime/runtime.hpp"

namespace {

using namespace cohelm;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Args {
  std::string topic;
  std::string type;
  int count{0};
  bool json{false};
  double timeout_s{0.0};
  double duration_s{0.0};
  double rate_hz{0.0};
  std::string payload;
  double wait_match_s{3.0};
  double linger_s{0.5};
  double delay_s{0.0};
};

/// Abbreviates long arrays for human output (every field is still named).
void abbreviate(nlohmann::ordered_json& j) {
  if (j.is_array() && j.size() > 16) {
    const std::size_t n = j.size();
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < 8; ++i) a.push_back(j[i]);
    a.push_back("... (" + std::to_string(n) + " elements)");
    j = a;
  } else if (j.is_array() || j.is_object()) {
    for (auto& x : j) abbreviate(x);
  }
}

template <class T>
int echo(const dds::Participant& pp, const Args& a, dds::Profile prof) {
  dds::Reader<T> r(pp, a.topic, prof, dds::QosConfig{}, true);
  int got = 0;
  const auto t0 = Clock::now();
  while (!g_stop.load() && (a.count <= 0 || got < a.count)) {
    if (a.timeout_s > 0 && std::chrono::duration<double>(Clock::now() - t0).count() > a.timeout_s) break;
    if (!r.wait(std::chrono::milliseconds(100))) continue;
    r.take_each([&](const T& s, const dds_sample_info_t&) {
      if (a.count > 0 && got >= a.count) return;
      nlohmann::ordered_json j = dds::to_json(s);
      if (a.json) {
        std::cout << j.dump() << '\n';
      } else {
        abbreviate(j);
        std::cout << j.dump(2) << "\n---\n";
      }
      ++got;
    });
    std::cout.flush();
  }
  if (a.count > 0 && got < a.count) {
    std::cerr << "cohelm-topic: received " << got << " of " << a.count << " samples on " << a.topic << '\n';
    return 1;
  }
  return 0;
}

template <class T>
int hz(const dds::Participant& pp, const Args& a, dds::Profile prof) {
  dds::Reader<T> r(pp, a.topic, prof, dds::QosConfig{}, true);
  std::vector<double> periods;
  std::optional<Clock::time_point> last;
  const auto t0 = Clock::now();
  auto report_at = t0 + std::chrono::seconds(1);
  uint64_t total = 0;
  while (!g_stop.load()) {
    const auto now = Clock::now();
    if (a.duration_s > 0 && std::chrono::duration<double>(now - t0).count() > a.duration_s) break;
    if (r.wait(std::chrono::milliseconds(20))) {
      r.take_each([&](const T&, const dds_sample_info_t&) {
        const auto t = Clock::now();
        if (last) periods.push_back(std::chrono::duration<double>(t - *last).count());
        last = t;
        ++total;
      });
    }
    if (Clock::now() >= report_at) {
      report_at += std::chrono::seconds(1);
      if (periods.empty()) {
        std::printf("%s: no samples\n", a.topic.c_str());
      } else {
        const double mean =
            std::accumulate(periods.begin(), periods.end(), 0.0) / static_cast<double>(periods.size());
        double var = 0.0;
        for (double p : periods) var += (p - mean) * (p - mean);
        const double sd = std::sqrt(var / static_cast<double>(periods.size()));
        const auto [mn, mx] = std::minmax_element(periods.begin(), periods.end());
        std::printf(
            "%s: rate %.2f Hz  period mean %.3f ms  jitter(sd) %.3f ms  min %.3f ms  max %.3f ms  (n=%zu)\n",
            a.topic.c_str(), 1.0 / mean, mean * 1e3, sd * 1e3, *mn * 1e3, *mx * 1e3, periods.size());
      }
      std::fflush(stdout);
      periods.clear();
    }
  }
  return total > 0 ? 0 : 1;
}

template <class T>
int pub(const dds::Participant& pp, const Args& a, dds::Profile prof) {
  dds::Owned<T> s;
  try {
    dds::from_json(nlohmann::ordered_json::parse(a.payload.empty() ? "{}" : a.payload), s.get());
  } catch (const std::exception& e) {
    std::cerr << "cohelm-topic: bad --json for " << msgs::Reflect<T>::type_name << ": " << e.what() << '\n';
    return 2;
  }
  const bool auto_stamp = a.payload.find("\"stamp_ns\"") == std::string::npos;
  dds::Writer<T> w(pp, a.topic, prof, dds::QosConfig{});
  // Give discovery a moment so that a single sample is not sent to nobody.
  const auto t0 = Clock::now();
  while (w.matched() == 0 && !g_stop.load() &&
         std::chrono::duration<double>(Clock::now() - t0).count() < a.wait_match_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Readers that the writer has matched may not have matched the writer yet (discovery is
  // not symmetric); a short delay lets a keep-last-1 writer's first samples reach them.
  std::this_thread::sleep_for(std::chrono::duration<double>(a.delay_s));
  const int count = a.count > 0 ? a.count : (a.rate_hz > 0 ? 0 : 1);
  const auto period =
      a.rate_hz > 0 ? std::chrono::duration<double>(1.0 / a.rate_hz) : std::chrono::duration<double>(0);
  auto next = Clock::now();
  int sent = 0;
  while (!g_stop.load() && (count == 0 || sent < count)) {
    if (auto_stamp) s->stamp_ns = dds::now_ns();
    if (!w.write(s.get())) {
      std::cerr << "cohelm-topic: " << dds::describe_rc("dds_write", w.last_rc()) << '\n';
      return 1;
    }
    ++sent;
    if (a.rate_hz > 0) {
      next += std::chrono::duration_cast<Clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }
  // Reliable delivery and late joiners of latched topics need the writer a while longer.
  const auto linger_end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.linger_s));
  while (!g_stop.load() && Clock::now() < linger_end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return 0;
}

struct TypeOps {
  std::string_view type_name;
  int (*echo)(const dds::Participant&, const Args&, dds::Profile);
  int (*hz)(const dds::Participant&, const Args&, dds::Profile);
  int (*pub)(const dds::Participant&, const Args&, dds::Profile);
};

const std::vector<TypeOps>& type_table() {
#define COHELM_TYPE_OPS(T) TypeOps{msgs::Reflect<T>::type_name, &echo<T>, &hz<T>, &pub<T>},
  static const std::vector<TypeOps> table{COHELM_FOR_EACH_TOPIC_TYPE(COHELM_TYPE_OPS)};
#undef COHELM_TYPE_OPS
  return table;
}

int list(const dds::Participant& pp, double duration_s) {
  struct Seen {
    std::string type;
    int writers{0};
    int readers{0};
  };
  std::map<std::string, Seen> topics;
  dds::Entity pubs(
      dds::check(dds_create_reader(pp.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                 "dds_create_reader(DCPSPublication)"));
  dds::Entity subs(
      dds::check(dds_create_reader(pp.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                 "dds_create_reader(DCPSSubscription)"));
  const auto own = dds_get_participant(pp.handle());
  dds_guid_t own_guid{};
  dds_get_guid(own, &own_guid);
  const auto end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  while (Clock::now() < end && !g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (int which = 0; which < 2; ++which) {
    const dds_entity_t rd = which == 0 ? pubs.handle() : subs.handle();
    for (;;) {
      void* buf[32] = {};
      dds_sample_info_t si[32];
      const dds_return_t n = dds_read(rd, buf, si, 32, 32);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        if (!si[i].valid_data) continue;
        const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(buf[i]);
        if (std::memcmp(&ep->participant_key, &own_guid, sizeof own_guid) == 0) continue;
        Seen& s = topics[ep->topic_name];
        s.type = ep->type_name;
        (which == 0 ? s.writers : s.readers)++;
      }
      dds_return_loan(rd, buf, n);
      if (n < 32) break;
    }
    // dds_read leaves samples in place; take them out so the loop above terminates.
    for (;;) {
      void* buf[32] = {};
      dds_sample_info_t si[32];
      const dds_return_t n = dds_take(rd, buf, si, 32, 32);
      if (n <= 0) break;
      dds_return_loan(rd, buf, n);
    }
  }
  if (topics.empty()) {
    std::cout << "no topics seen on domain " << pp.domain() << " within " << duration_s << " s\n";
    return 0;
  }
  std::printf("%-20s %-40s %8s %8s\n", "topic", "type", "writers", "readers");
  for (const auto& [name, s] : topics)
    std::printf("%-20s %-40s %8d %8d\n", name.c_str(), s.type.c_str(), s.writers, s.readers);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cohelm-topic: list, echo, hz and pub on the cohelm DDS domain"};
  app.require_subcommand(1);
  std::optional<int> domain;
  app.add_option("--domain", domain, "DDS domain id (default: $COHELM_DOMAIN, else Cyclone's default)");
  std::optional<std::string> security_dir;
  app.add_option("--security", security_dir,
                 "DDS Security directory made by `cohelm security init`, role cohelm-topic or "
                 "$COHELM_SECURITY_ROLE (default: $COHELM_SECURITY_DIR)");
  Args a;
  auto* c_list = app.add_subcommand("list", "topics seen on the domain");
  c_list->add_option("--duration", a.duration_s, "how long to listen, s")->default_val(2.0);
  auto add_topic = [&](CLI::App* c) {
    c->add_option("topic", a.topic, "topic name")->required();
    c->add_option("--type", a.type, "IDL type, e.g. cohelm::control::VelocityCommand (for renamed topics)");
  };
  auto* c_echo = app.add_subcommand("echo", "print samples, every field");
  add_topic(c_echo);
  c_echo->add_option("--count", a.count, "stop after N samples (exit 1 if fewer arrive before --timeout)");
  c_echo->add_flag("--json", a.json, "one compact JSON object per line, arrays in full");
  c_echo->add_option("--timeout", a.timeout_s, "give up after S seconds");
  auto* c_hz = app.add_subcommand("hz", "rate and jitter of a topic");
  add_topic(c_hz);
  c_hz->add_option("--duration", a.duration_s, "stop after S seconds");
  auto* c_pub = app.add_subcommand("pub", "publish samples");
  add_topic(c_pub);
  c_pub->add_option("--json", a.payload,
                    "the sample as JSON; absent fields are zero, stamp_ns is set when absent");
  c_pub->add_option("--rate", a.rate_hz, "publish repeatedly at HZ until Ctrl-C or --count");
  c_pub->add_option("--count", a.count, "number of samples");
  c_pub->add_option("--wait-match", a.wait_match_s,
                    "wait up to S seconds for a reader before the first sample");
  c_pub->add_option("--delay", a.delay_s, "wait S seconds after the first match before publishing");
  c_pub->add_option("--linger", a.linger_s, "keep the writer S seconds after the last sample");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    dds::Participant pp(dds::resolve_domain(domain), dds::resolve_security(security_dir, "cohelm-topic"));
    if (c_list->parsed()) return list(pp, a.duration_s);
    std::string type = a.type;
    dds::Profile prof = dds::Profile::Sensor;
    if (const auto* info = dds::topics::find(a.topic)) {
      if (type.empty()) type = info->type_name;
      prof = info->profile;
    }
    if (type.empty()) {
      std::cerr << "cohelm-topic: unknown topic '" << a.topic << "': give --type\n";
      return 2;
    }
    for (const TypeOps& t : type_table()) {
      if (t.type_name != type) continue;
      if (c_echo->parsed()) return t.echo(pp, a, prof);
      if (c_hz->parsed()) return t.hz(pp, a, prof);
      return t.pub(pp, a, prof);
    }
    std::cerr << "cohelm-topic: unknown type '" << type << "'\n";
    return 2;
  } catch (const dds::SecurityError& e) {
    std::cerr << "cohelm-topic: security set-up rejected: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cohelm-topic: " << e.what() << '\n';
    return 1;
  }
}
