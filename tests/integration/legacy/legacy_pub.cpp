// it_legacy_pub: a publisher of topic types as they were before issue 16
// (before_issue16.idl), on the domain of $COHELM_DOMAIN, with the QoS of today's profiles
// (common/dds/qos.cpp: command = reliable, volatile, deadline 0.1 s, lease 0.5 s; latched
// = reliable, transient local). Plain Cyclone C API: it must not link today's types.
//   it_legacy_pub guidance PHI_D_RAD                  active guidance at 50 Hz
//   it_legacy_pub trial-start PARTICIPANT MODE DETAIL one TRIAL_START (trial 1), latched
// Prints "[it_legacy_pub] ready" once writing, runs until SIGINT/SIGTERM, exits 0.
#include <dds/dds.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "before_issue16.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int fail(const char* what, dds_return_t rc) {
  std::fprintf(stderr, "[it_legacy_pub] %s: %s\n", what, dds_strretcode(rc));
  return 1;
}

int usage() {
  std::fprintf(stderr, "usage: it_legacy_pub guidance PHI_D_RAD | trial-start PARTICIPANT MODE DETAIL\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string what = argv[1];
  const bool guidance = what == "guidance" && argc == 3;
  const bool trial = what == "trial-start" && argc == 5;
  if (!guidance && !trial) return usage();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const char* dom = std::getenv("COHELM_DOMAIN");
  const auto domain = static_cast<dds_domainid_t>(dom != nullptr ? std::atoi(dom) : 0);
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  if (pp < 0) return fail("participant", pp);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(50));
  dds_entity_t topic = 0;
  if (guidance) {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_deadline(q, DDS_MSECS(100));
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(500));
    topic = dds_create_topic(pp, &cohelm_control_HapticGuidance_desc, "control/guidance", nullptr, nullptr);
  } else {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    topic = dds_create_topic(pp, &cohelm_mission_TrialEvent_desc, "trial/event", nullptr, nullptr);
  }
  if (topic < 0) return fail("topic", topic);
  const dds_entity_t w = dds_create_writer(pp, topic, q, nullptr);
  dds_delete_qos(q);
  if (w < 0) return fail("writer", w);

  int rc = 0;
  if (trial) {
    cohelm_mission_TrialEvent e{};
    e.stamp_ns = now_ns();
    e.kind = cohelm_mission_EVENT_TRIAL_START;
    e.trial_index = 1;
    e.participant = std::atoi(argv[2]);
    std::snprintf(e.mode, sizeof e.mode, "%s", argv[3]);
    e.value = 1;
    std::snprintf(e.detail, sizeof e.detail, "%s", argv[4]);
    const dds_return_t r = dds_write(w, &e);
    if (r < 0) rc = fail("write", r);
  }
  std::printf("[it_legacy_pub] ready\n");
  std::fflush(stdout);
  while (g_stop == 0 && rc == 0) {
    if (guidance) {
      cohelm_control_HapticGuidance g{};
      g.stamp_ns = now_ns();
      g.phi_d_rad = std::atof(argv[2]);
      g.kp_n_rad = 4.0;  // control's default guidance gains
      g.kd_n_s_rad = 0.1;
      g.active = true;
      g.blend = 1.0;
      const dds_return_t r = dds_write(w, &g);
      if (r < 0) rc = fail("write", r);
    }
    dds_sleepfor(DDS_MSECS(20));
  }
  dds_delete(pp);
  return rc;
}
