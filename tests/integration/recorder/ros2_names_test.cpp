// dds.ros2_names: a real service (vehicle_io, sim backend) publishes its topics also as
// rt/cohelm/<name> with the ROS 2 type name cohelm::msg::dds_::<Type>_, which a plain Cyclone
// reader of that type (generated from our IDL by idl/gen_reflect.py --ros2) receives, in plain
// CDR (XCDR1, what rmw_cyclonedds exchanges); and nothing appears there when the option is off.
#include <gtest/gtest.h>

#include <dds/ddsi/ddsi_serdata.h>

#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

using namespace cohelm;
using cohelm::testing::bin;
using cohelm::testing::Process;

namespace {

// A reader of the ROS-named topic with the plain C API: topic, QoS and type as a ROS 2
// subscriber would create them (reliable would not match a best-effort sensor writer).
struct RosReader {
  dds_entity_t topic{0};
  dds_entity_t reader{0};
  RosReader(const dds::Participant& pp, const char* name, const dds_topic_descriptor_t* desc) {
    topic = dds_create_topic(pp.handle(), desc, name, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    reader = dds_create_reader(pp.handle(), topic, q, nullptr);
    dds_delete_qos(q);
  }
  ~RosReader() {
    dds_delete(reader);
    dds_delete(topic);
  }
  int32_t matched() const {
    dds_subscription_matched_status_t s{};
    dds_get_subscription_matched_status(reader, &s);
    return static_cast<int32_t>(s.current_count);
  }
};

}  // namespace

TEST(Ros2Names, VehicleStateReachesAPlainReaderOfTheRosType) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  using Ros = cohelm_msg_dds__VehicleState_;
  using R = msgs::Reflect<cohelm_vehicle_VehicleState>;
  EXPECT_EQ(R::ros2_type_name, "cohelm::msg::dds_::VehicleState_");
  RosReader r(pp, "rt/cohelm/vehicle/state", R::ros2_descriptor());
  ASSERT_GT(r.reader, 0);
  Process vio("vehicle_io",
              {bin("vehicle_io"), "--set", "dds.ros2_names=true", "--set", "rates.stats_period_s=0"});
  ASSERT_TRUE(vio.wait_ready());
  for (int i = 0; i < 1000 && r.matched() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(r.matched(), 0);

  // The matched writer is vehicle_io's, under the ROS names.
  dds_instance_handle_t pubs[4];
  ASSERT_EQ(dds_get_matched_publications(r.reader, pubs, 4), 1);
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(r.reader, pubs[0]);
  ASSERT_NE(ep, nullptr);
  EXPECT_STREQ(ep->topic_name, "rt/cohelm/vehicle/state");
  EXPECT_STREQ(ep->type_name, "cohelm::msg::dds_::VehicleState_");
  dds_builtintopic_free_endpoint(ep);

  // Samples arrive, in plain CDR, and decode into the ROS type with live values.
  int got = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (got < 5 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    ddsi_serdata* sd[8] = {};
    dds_sample_info_t si[8];
    const int n = dds_takecdr(r.reader, sd, 8, si, DDS_ANY_STATE);
    for (int i = 0; i < n; ++i) {
      if (si[i].valid_data) {
        unsigned char hdr[4];
        ddsi_serdata_to_ser(sd[i], 0, 4, hdr);
        EXPECT_EQ(hdr[0], 0x00);
        EXPECT_EQ(hdr[1], 0x01);  // CDR_LE (XCDR1): what rmw_cyclonedds exchanges
        Ros s{};
        ASSERT_TRUE(ddsi_serdata_to_sample(sd[i], &s, nullptr, nullptr));
        EXPECT_LT(std::abs(static_cast<double>(dds::now_ns() - s.stamp_ns)) * 1e-9, 5.0);
        EXPECT_GT(s.battery_v, 5.0);
        EXPECT_GT(s.camera_distance_m, 0.0);
        ++got;
      }
      ddsi_serdata_unref(sd[i]);
    }
    if (n <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GE(got, 5);
  EXPECT_EQ(vio.stop(), 0);
}

TEST(Ros2Names, OffByDefault) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  RosReader r(pp, "rt/cohelm/vehicle/state", msgs::Reflect<cohelm_vehicle_VehicleState>::ros2_descriptor());
  dds::Reader<cohelm_vehicle_VehicleState> plain(pp, std::string(dds::topics::kVehicleState),
                                                 dds::Profile::Sensor, {}, true);
  Process vio("vehicle_io", {bin("vehicle_io"), "--set", "rates.stats_period_s=0"});
  ASSERT_TRUE(vio.wait_ready());
  // Once the ordinary topic flows, discovery is done: the ROS-named one has no writer.
  ASSERT_TRUE(plain.wait(std::chrono::seconds(20)));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_EQ(r.matched(), 0);
  EXPECT_EQ(vio.stop(), 0);
}
