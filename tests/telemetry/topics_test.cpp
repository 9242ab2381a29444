// The topics table (lib/telemetry/include/ddmr/telemetry/topics.hpp): every row names the
// IDL type that is actually registered for it, its QoS becomes the Fast DDS QoS it says,
// the monitor's reader of each ddmr topic matches the publisher's writer, and the ROS 2
// rows keep rosidl's naming and the QoS that both reliable and best-effort readers match.

#include "ddmr/telemetry/topics.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "ddmr/scenario/scenario.hpp"
#include "ddmr/telemetry/dds_topic.hpp"
#include "ddmr/telemetry/topic_qos.hpp"

namespace ddmr::telemetry {
namespace {

using namespace eprosima::fastdds::dds;

TEST(TopicTable, EveryRowNamesItsIdlType) {
  for (const TopicSpec& t : kTopics) {
    EXPECT_EQ(type_support(t.id).get_type_name(), t.type_name) << t.name;
  }
}

TEST(TopicTable, NamesAreUnique) {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    for (std::size_t j = i + 1; j < kTopics.size(); ++j) {
      EXPECT_NE(std::string_view(kTopics[i].name), kTopics[j].name);
    }
  }
}

TEST(TopicTable, Ros2RowsUseRosidlNaming) {
  for (const TopicSpec& t : kTopics) {
    const std::string_view name = t.name;
    const std::string_view type = t.type_name;
    if (t.family == TopicFamily::kRos2) {
      EXPECT_TRUE(name.starts_with("rt/")) << name;
      EXPECT_NE(type.find("::msg::dds_::"), std::string_view::npos) << type;
      EXPECT_TRUE(type.ends_with("_")) << type;
      // Reliable keep-last 1, volatile: rviz2 (reliable) and best-effort readers match.
      EXPECT_EQ(t.qos.reliability, Reliability::kReliable) << name;
      EXPECT_EQ(t.qos.durability, Durability::kVolatile) << name;
      EXPECT_EQ(t.qos.writer_depth, 1) << name;
      EXPECT_EQ(t.qos.deadline_ms, 0) << name;
    } else {
      EXPECT_TRUE(name.starts_with("ddmr/")) << name;
      EXPECT_TRUE(type.starts_with("ddmr::telemetry::")) << type;
    }
  }
  EXPECT_EQ(ros2_name(topic(TopicId::kRos2Odometry)), "/<robot_id>/odom");
}

TEST(TopicTable, StateRateIsTheConfigurationDefault) {
  EXPECT_EQ(topic(TopicId::kRobotState).nominal_rate_hz, scenario::TelemetryConfig{}.state_rate_hz);
}

// What a DDS reader requests must be offered by the writer (DDS's request/offered rules).
TEST(TopicQos, MonitorReadersMatchTheWriters) {
  for (const TopicSpec& t : kTopics) {
    const DataWriterQos w = writer_qos(t.qos);
    const DataReaderQos r = reader_qos(t.qos);
    EXPECT_FALSE(r.reliability().kind == RELIABLE_RELIABILITY_QOS &&
                 w.reliability().kind != RELIABLE_RELIABILITY_QOS)
        << t.name;
    EXPECT_GE(w.durability().kind, r.durability().kind) << t.name;
    EXPECT_LE(w.deadline().period, r.deadline().period) << t.name;
  }
}

TEST(TopicQos, RowBecomesFastDdsQos) {
  const TopicQos q{Reliability::kReliable, Durability::kTransientLocal, 5, 7, 2500};
  const DataWriterQos w = writer_qos(q);
  EXPECT_EQ(w.reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 5);
  EXPECT_EQ(w.deadline().period, eprosima::fastrtps::Duration_t(2, 500'000'000u));
  EXPECT_EQ(w.reliability().max_blocking_time, eprosima::fastrtps::Duration_t(0, 1'000'000u));
  const DataReaderQos r = reader_qos(q);
  EXPECT_EQ(r.reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.durability().kind, TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.history().depth, 7);
  EXPECT_EQ(r.deadline().period, eprosima::fastrtps::Duration_t(2, 500'000'000u));

  const TopicQos b{Reliability::kBestEffort, Durability::kVolatile, 8, 64, 0};
  EXPECT_EQ(writer_qos(b).reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(b).durability().kind, VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(writer_qos(b).deadline().period, DATAWRITER_QOS_DEFAULT.deadline().period);
}

}  // namespace
}  // namespace ddmr::telemetry
