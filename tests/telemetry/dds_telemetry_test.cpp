// DdsTelemetry's ROS 2 topics over DDS, read by a plain Fast DDS reader as a ROS 2 node's rmw
// would subscribe to them (rmw's mapping: ROS 2 topic /NS/odom is DDS topic rt/NS/odom, type
// nav_msgs::msg::dds_::Odometry_): each robot under its own namespace, its frames in it, and
// an id that ROS 2 names cannot hold mapped (docs/telemetry.md).

#include "ddmr/telemetry/dds_telemetry.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "ddmr/telemetry/gen/ros2_msgsPubSubTypes.h"

// As peer_identities_test.cpp: Debian's Fast DDS 2.9.1 deletes a statistics writer with a
// size mismatch inside the library when a participant goes.
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}

namespace ddmr::telemetry {
namespace {

using namespace eprosima::fastdds::dds;

// docs/testing.md: this test's DDS domains are 210..221.
int test_domain() {
  return 210 + static_cast<int>(::getpid() % 12);
}

TEST(DdsTelemetry, EachRobotsRos2OdometryIsInItsOwnNamespace) {
  const int domain = test_domain();
  DomainParticipant* p =
      DomainParticipantFactory::get_instance()->create_participant(domain, PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(p, nullptr);
  TypeSupport type(new nav_msgs::msg::dds_::Odometry_PubSubType());
  ASSERT_EQ(type.register_type(p), ReturnCode_t::RETCODE_OK);
  Topic* topic = p->create_topic("rt/robot_01/odom", type.get_type_name(), TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  Subscriber* sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = RELIABLE_RELIABILITY_QOS;  // rviz2's default
  DataReader* reader = sub->create_datareader(topic, rq);
  ASSERT_NE(reader, nullptr);
  {
    DdsConfig c;
    c.domain_id = domain;
    c.robot_id = "robot-01";  // '-' is no ROS 2 name character: namespace robot_01
    c.ros2_compat = true;
    DdsTelemetry dds(c);
    runtime::StateSample s;
    s.record.estimate.x_m = 1.25;
    nav_msgs::msg::dds_::Odometry_ odom;
    SampleInfo info;
    bool got = false;
    // Discovery has no deadline: publish until the reader has a sample, for at most 60 s.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!got && std::chrono::steady_clock::now() < deadline) {
      dds.on_state(s, 0.5);
      if (reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000))) {
        got = reader->take_next_sample(&odom, &info) == ReturnCode_t::RETCODE_OK;
      }
    }
    ASSERT_TRUE(got) << "no odometry on rt/robot_01/odom in 60 s";
    EXPECT_EQ(odom.header().frame_id(), "robot_01/odom");
    EXPECT_EQ(odom.child_frame_id(), "robot_01/base_link");
    EXPECT_EQ(odom.pose().pose().position().x(), 1.25);
  }
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
}

}  // namespace
}  // namespace ddmr::telemetry
