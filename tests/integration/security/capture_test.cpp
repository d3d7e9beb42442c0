// What an eavesdropper on the link sees: tcpdump captures loopback traffic on this test's
// DDS ports while vehicle_io is commanded by a cohelm-topic publisher, once plain (domain
// $COHELM_PLAIN_DOMAIN, 94: topic names, type names and the commanded value are in the
// capture, which shows the check can see them) and once secured ($COHELM_DOMAIN, 93: none of
// them are, though the commands were applied). CMake claims both for this test.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tests/integration/security/sec_util.hpp"

using namespace cohelm;
using namespace cohelm::sec_test;
using cohelm::testing::bin;
using cohelm::testing::Process;

namespace {

// An unusual commanded speed whose 8 CDR bytes (little-endian double) mark the payload.
constexpr double kMarker = 0.1234567891234;

struct Capture {
  std::string bytes;
  std::size_t packets{0};
};

// RTPS ports of a domain with Cyclone's default mapping: 7400 + 250 * domain + [0, 250).
std::string port_filter(int domain) {
  const int base = 7400 + 250 * domain;
  return "udp portrange " + std::to_string(base) + "-" + std::to_string(base + 249);
}

Capture capture_run(int domain, const std::vector<std::string>& vio_env,
                    const std::vector<std::string>& pub_env, const std::string& pcap) {
  Capture c;
  const std::string d = std::to_string(domain);
  Process dump("tcpdump", {"/usr/bin/tcpdump", "-i", "lo", "-n", "-U", "-w", pcap, port_filter(domain)});
  EXPECT_TRUE(dump.wait_for("listening on", std::chrono::seconds(10))) << "tcpdump did not start";
  {
    Process vio("vehicle_io", {bin("vehicle_io"), "--domain", d, "--set", "rates.stats_period_s=0"}, vio_env);
    EXPECT_TRUE(vio.wait_ready(std::chrono::seconds(30)));
    char json[128];
    std::snprintf(json, sizeof json, R"({"v_xi_m_s": %.13f, "depth_m": -1})", kMarker);
    Process pub("pub",
                {bin("cohelm-topic"), "--domain", d, "pub", "control/command", "--json", json, "--rate", "50",
                 "--count", "200", "--wait-match", "20"},
                pub_env);
    EXPECT_TRUE(vio.wait_for("failsafe cleared", std::chrono::seconds(30)))
        << "the commands were not applied";
    const auto rc = pub.wait_exit(std::chrono::seconds(60));
    EXPECT_TRUE(rc.has_value() && *rc == 0);
    EXPECT_EQ(vio.stop(), 0);
  }
  dump.stop();
  if (std::FILE* f = std::fopen(pcap.c_str(), "rb")) {
    char buf[65536];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) c.bytes.append(buf, n);
    std::fclose(f);
  }
  const auto rd = cohelm::testing::run("tcpdump-r", {"/usr/bin/tcpdump", "-n", "-r", pcap});
  for (char ch : rd.second) c.packets += ch == '\n' ? 1 : 0;
  return c;
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++n;
  return n;
}

// Occurrences of a topic name outside a <topic>..</topic> grant of a permissions document.
std::size_t outside_grants(const std::string& bytes, const std::string& topic) {
  return count(bytes, topic) - count(bytes, "<topic>" + topic + "</topic>");
}

// A domain id from the environment CMake sets (cohelm_claim_domain); -1 when unset.
int domain_from_env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoi(v) : -1;
}

const char* const kTopics[] = {"control/command", "vehicle/state", "camera/image", "sim/truth"};

}  // namespace

TEST(SecurityCapture, NoTopicNamesOrPayloadInClearWhenSecured) {
  const Material& m = material();
  ASSERT_EQ(access("/usr/bin/tcpdump", X_OK), 0) << "tcpdump is missing (Debian package tcpdump)";
  const int plain_domain = domain_from_env("COHELM_PLAIN_DOMAIN");
  const int secured_domain = domain_from_env("COHELM_DOMAIN");
  ASSERT_GE(plain_domain, 0) << "COHELM_PLAIN_DOMAIN is unset: run this through ctest, which sets it";
  ASSERT_GE(secured_domain, 0) << "COHELM_DOMAIN is unset: run this through ctest, which sets it";
  const Capture plain = capture_run(plain_domain, {}, {}, m.root + "/plain.pcap");
  const Capture secured = capture_run(secured_domain, as_role(m.good, "vehicle_io"),
                                      as_role(m.good, "control"), m.root + "/secured.pcap");
  std::printf("captured: plain %zu packets %zu bytes, secured %zu packets %zu bytes\n", plain.packets,
              plain.bytes.size(), secured.packets, secured.bytes.size());
  ASSERT_GT(plain.packets, 200u);
  ASSERT_GT(secured.packets, 200u) << "the secured run produced no traffic to inspect";
  for (const char* t : kTopics) {
    EXPECT_GT(outside_grants(plain.bytes, t), 0u) << t << " not seen even in plain DDS";
    EXPECT_EQ(outside_grants(secured.bytes, t), 0u)
        << t << " visible outside the permissions grants when secured";
    std::printf("%-16s plain: %zu occurrences; secured: %zu, all inside permissions grants\n", t,
                count(plain.bytes, t), count(secured.bytes, t));
  }
  std::string value(8, '\0');
  std::memcpy(value.data(), &kMarker, 8);
  for (const std::string& mk : {std::string("cohelm::control::VelocityCommand"),
                                std::string("cohelm::vehicle::VehicleState"), value}) {
    const std::string label = mk == value ? "the commanded value" : mk;
    EXPECT_GT(count(plain.bytes, mk), 0u) << label << " not seen even in plain DDS";
    EXPECT_EQ(count(secured.bytes, mk), 0u) << label << " visible in the secured capture";
  }
}
