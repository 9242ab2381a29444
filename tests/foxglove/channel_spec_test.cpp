#include "ddmr/foxglove/channel_spec.hpp"

#include <gtest/gtest.h>

#include <set>

namespace ddmr::foxglove {
namespace {

TEST(ChannelSpec, EveryChannelOfARobotUnderItsId) {
  const auto channels = robot_channels("robot-01");
  ASSERT_EQ(channels.size(), kChannelKinds);
  std::set<std::string> topics;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const ChannelSpec& c = channels[i];
    EXPECT_EQ(static_cast<std::size_t>(c.kind), i);
    EXPECT_EQ(c.topic, "/robot-01/" + std::string(topic_suffix(c.kind)));
    EXPECT_EQ(c.message_encoding, "cdr");
    EXPECT_FALSE(c.schema.empty()) << c.topic;
    topics.insert(c.topic);
  }
  EXPECT_EQ(topics.size(), kChannelKinds);
}

TEST(ChannelSpec, OwnTypesAreOmgidlAndRosTypesRos2msg) {
  const auto channels = robot_channels("r");
  const ChannelSpec& state = channels[static_cast<std::size_t>(ChannelKind::kState)];
  EXPECT_EQ(state.topic, "/r/state");
  EXPECT_EQ(state.schema_encoding, "omgidl");
  EXPECT_EQ(state.schema_name, "ddmr::telemetry::RobotState");
  EXPECT_EQ(state.source, ChannelSource::kRobotState);
  const ChannelSpec& odom = channels[static_cast<std::size_t>(ChannelKind::kOdometry)];
  EXPECT_EQ(odom.topic, "/r/odom");
  EXPECT_EQ(odom.schema_encoding, "ros2msg");
  EXPECT_EQ(odom.schema_name, "nav_msgs/msg/Odometry");
  const ChannelSpec& path = channels[static_cast<std::size_t>(ChannelKind::kPath)];
  EXPECT_TRUE(path.latched);
  EXPECT_EQ(path.source, ChannelSource::kPath);
  EXPECT_FALSE(odom.latched);
  EXPECT_EQ(channels[static_cast<std::size_t>(ChannelKind::kDiagnostics)].source,
            ChannelSource::kLoopStats);
  EXPECT_EQ(channels[static_cast<std::size_t>(ChannelKind::kEvents)].schema_name,
            "ddmr::telemetry::Event");
}

TEST(ChannelSpec, FramesAreTheWorldAndTheRobotsBody) {
  EXPECT_EQ(kWorldFrame, "odom");
  EXPECT_EQ(body_frame("robot-01"), "robot-01/base_link");
}

}  // namespace
}  // namespace ddmr::foxglove
