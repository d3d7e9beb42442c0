// The command profile's status events, seen by a reader in this process while a real
// writer process (cohelm-topic pub) writes, stops writing, and is killed with SIGKILL.
#include <gtest/gtest.h>
#include <signal.h>

#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

using namespace cohelm;
using cohelm::testing::bin;
using cohelm::testing::Process;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

TEST(QosEvents, DeadlineMissedThenLivelinessLostAfterSigkill) {
  dds::QosConfig q;  // the defaults the writer process uses too: deadline 0.1 s, lease 0.5 s
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Reader<cohelm_control_VelocityCommand> r(pp, std::string(dds::topics::kControlCommand),
                                                dds::Profile::Command, q);

  // 20 samples at 50 Hz, then the writer stays alive without writing.
  Process pub("pub", {bin("cohelm-topic"), "pub", "control/command", "--json", R"({"v_xi_m_s": 0.1})",
                      "--rate", "50", "--count", "20", "--wait-match", "10", "--linger", "60"});
  dds::Owned<cohelm_control_VelocityCommand> s;
  int got = 0;
  const auto t0 = Clock::now();
  while (got < 20 && since(t0) < 15.0) {
    if (r.wait(std::chrono::milliseconds(100))) {
      got += r.take_each([](const cohelm_control_VelocityCommand&, const dds_sample_info_t&) {});
    }
  }
  ASSERT_GE(got, 15) << "samples did not arrive";
  dds::ReaderEvents ev = r.poll_events();
  EXPECT_EQ(ev.matched_current, 1);
  EXPECT_EQ(ev.alive_count, 1);

  // Writing stopped: the deadline (0.1 s) is missed while the writer stays alive.
  const auto t_stop = Clock::now();
  uint32_t missed = 0;
  while (missed == 0 && since(t_stop) < 2.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ev = r.poll_events();
    missed += ev.deadline_missed_change;
  }
  EXPECT_GT(missed, 0u) << "no deadline missed within 2 s of the last sample";
  EXPECT_EQ(r.poll_events().alive_count, 1) << "a writer that only stops writing is still alive";

  // SIGKILL: the writer cannot say goodbye; liveliness must expire within the lease.
  pub.signal(SIGKILL);
  const auto t_kill = Clock::now();
  double lost_after = -1.0;
  while (since(t_kill) < 5.0) {
    ev = r.poll_events();
    if (ev.not_alive_change > 0 || ev.alive_count == 0) {
      lost_after = since(t_kill);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GE(lost_after, 0.0) << "liveliness was not lost within 5 s of SIGKILL";
  std::printf("liveliness lost %.3f s after SIGKILL (lease %.3f s)\n", lost_after, q.command_lease_s);
  // The lease plus one lease-check period of slack for scheduling on a loaded machine.
  EXPECT_LE(lost_after, q.command_lease_s + 0.25);
}

TEST(QosEvents, ProfilesHoldWhatDesignSays) {
  dds::QosConfig cfg;
  cfg.command_deadline_s = 0.08;
  cfg.command_lease_s = 0.4;
  auto check_profile = [&](dds::Profile p, dds_reliability_kind_t rel, dds_durability_kind_t dur,
                           dds_duration_t deadline, dds_duration_t lease) {
    dds::Qos q = dds::make_qos(p, cfg);
    dds_reliability_kind_t r{};
    dds_duration_t blk{};
    ASSERT_TRUE(dds_qget_reliability(q.get(), &r, &blk));
    EXPECT_EQ(r, rel);
    dds_durability_kind_t d{};
    ASSERT_TRUE(dds_qget_durability(q.get(), &d));
    EXPECT_EQ(d, dur);
    dds_history_kind_t h{};
    int32_t depth = 0;
    ASSERT_TRUE(dds_qget_history(q.get(), &h, &depth));
    EXPECT_EQ(h, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(depth, 1);
    dds_duration_t dl = DDS_INFINITY;
    if (dds_qget_deadline(q.get(), &dl))
      EXPECT_EQ(dl, deadline);
    else
      EXPECT_EQ(deadline, DDS_INFINITY);
    dds_liveliness_kind_t lk{};
    dds_duration_t ls = DDS_INFINITY;
    if (dds_qget_liveliness(q.get(), &lk, &ls)) {
      EXPECT_EQ(lk, DDS_LIVELINESS_AUTOMATIC);
      EXPECT_EQ(ls, lease);
    } else {
      EXPECT_EQ(lease, DDS_INFINITY);
    }
  };
  check_profile(dds::Profile::Sensor, DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, DDS_INFINITY,
                DDS_INFINITY);
  check_profile(dds::Profile::Command, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, DDS_MSECS(80),
                DDS_MSECS(400));
  check_profile(dds::Profile::Latched, DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, DDS_INFINITY,
                DDS_INFINITY);
  // The listener variant requests no deadline or lease, so it matches any writer.
  dds::Qos l = dds::make_listener_qos(dds::Profile::Command, cfg);
  dds_duration_t dl = 0;
  EXPECT_FALSE(dds_qget_deadline(l.get(), &dl) && dl != DDS_INFINITY);
}
