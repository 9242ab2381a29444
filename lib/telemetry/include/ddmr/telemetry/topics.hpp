#pragma once

// Every DDS topic ddmr publishes, as one table: its name, its IDL type, its QoS and its
// nominal rate. The publisher (DdsTelemetry) creates its writers from it, `ddmr monitor`
// (DdsMonitor) its readers, and the table in docs/telemetry.md is generated from it
// (tests/tools/topics_table.cpp; the test telemetry.topics_doc fails when they differ).
// Adding a topic: its IDL type, a TopicId and a row here, its case in dds_topic.cpp, the
// code that writes it. Plain data, no Fast DDS headers: cheap to include anywhere.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ddmr::telemetry {

/// Also the row's index in kTopics.
enum class TopicId : std::uint8_t {
  kRobotState,
  kLoopStats,
  kEvents,
  kRos2Odometry,
  kRos2ReferencePose,
  kCommands,
};

/// kDdmr: always published, read by `ddmr monitor`. kRos2: published with
/// telemetry.ros2_compat, for ROS 2 tools (rosidl's names: topic rt/<name>, type
/// <pkg>::msg::dds_::<Msg>_), each robot under its own namespace: the row's `<robot_id>` is
/// the robot's (ros2_namespace.hpp); ddmr itself does not read them. kOperator: written by
/// `ddmr ctl`, read by the robot it addresses (docs/security.md).
enum class TopicFamily : std::uint8_t { kDdmr, kRos2, kOperator };

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
/// kTransientLocal: a reader that joins late receives the writer's history (its depth).
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };

/// History is always keep-last: a slow reader costs the writer memory bounded by the depth,
/// never a wait (the writer's blocking is capped in topic_qos.cpp).
struct TopicQos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int writer_depth = 1;          ///< samples kept per instance (robot) by the writer
  int reader_depth = 1;          ///< by `ddmr monitor`'s reader: room for a 4 Hz refresh
  std::int64_t deadline_ms = 0;  ///< the promised/required period between samples; 0: none
};

struct TopicSpec {
  TopicId id;
  TopicFamily family;
  const char* name;       ///< the DDS topic name
  const char* type_name;  ///< the registered type name: the IDL type's, checked at creation
  TopicQos qos;
  double nominal_rate_hz;  ///< with the default configuration; 0: on change
  const char* rate_note;   ///< what sets the rate, for the docs ("" if nothing)
};

inline constexpr std::array<TopicSpec, 6> kTopics{{
    {TopicId::kRobotState,
     TopicFamily::kDdmr,
     "ddmr/robot_state",
     "ddmr::telemetry::RobotState",
     {Reliability::kBestEffort, Durability::kVolatile, 8, 64, 0},
     50.0,
     "`telemetry.state_rate_hz`, up to the loop rate"},
    {TopicId::kLoopStats,
     TopicFamily::kDdmr,
     "ddmr/loop_stats",
     "ddmr::telemetry::LoopStats",
     {Reliability::kReliable, Durability::kVolatile, 4, 8, 0},
     1.0,
     ""},
    // Transient local: a monitor that joins late receives the last 32 events of each robot.
    {TopicId::kEvents,
     TopicFamily::kDdmr,
     "ddmr/events",
     "ddmr::telemetry::Event",
     {Reliability::kReliable, Durability::kTransientLocal, 32, 32, 0},
     0.0,
     ""},
    // Reliable with keep-last 1: both reliable (rviz2's default) and best-effort ROS 2
    // readers match, and a slow reader costs the writer nothing.
    {TopicId::kRos2Odometry,
     TopicFamily::kRos2,
     "rt/<robot_id>/odom",
     "nav_msgs::msg::dds_::Odometry_",
     {Reliability::kReliable, Durability::kVolatile, 1, 1, 0},
     50.0,
     "as `ddmr/robot_state`"},
    {TopicId::kRos2ReferencePose,
     TopicFamily::kRos2,
     "rt/<robot_id>/reference_pose",
     "geometry_msgs::msg::dds_::PoseStamped_",
     {Reliability::kReliable, Durability::kVolatile, 1, 1, 0},
     50.0,
     "as `ddmr/robot_state`"},
    // Volatile: a robot that starts later must never act on an old command. Keep-last 16
    // per robot: a burst of commands (and the heartbeats between them) is not thinned out.
    {TopicId::kCommands,
     TopicFamily::kOperator,
     "ddmr/commands",
     "ddmr::telemetry::Command",
     {Reliability::kReliable, Durability::kVolatile, 16, 16, 0},
     0.0,
     "`ddmr ctl`; heartbeats at `ddmr ctl heartbeat --period`"},
}};

inline constexpr std::size_t kTopicCount = kTopics.size();

[[nodiscard]] constexpr const TopicSpec& topic(TopicId id) noexcept {
  return kTopics[static_cast<std::size_t>(id)];
}

// The table is indexed by TopicId.
static_assert([] {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    if (static_cast<std::size_t>(kTopics[i].id) != i) {
      return false;
    }
  }
  return true;
}());

/// The ROS 2 name of a kRos2 topic: "rt/<robot_id>/odom" is "/<robot_id>/odom".
[[nodiscard]] constexpr std::string_view ros2_name(const TopicSpec& t) noexcept {
  std::string_view n = t.name;
  return n.substr(n.find('/'));
}

}  // namespace ddmr::telemetry
