#include "ddmr/foxglove/channel_spec.hpp"

#include "ddmr/foxglove/schema_texts.hpp"

namespace ddmr::foxglove {
namespace {

struct KindRow {
  ChannelKind kind;
  ChannelSource source;
  std::string_view suffix;
  std::string_view schema_name;
  bool omgidl;  // else ros2msg
  bool latched;
};

constexpr std::array<KindRow, kChannelKinds> kRows{{
    {ChannelKind::kState, ChannelSource::kRobotState, "state", "ddmr::telemetry::RobotState", true,
     false},
    {ChannelKind::kLoopStats, ChannelSource::kLoopStats, "loop_stats", "ddmr::telemetry::LoopStats",
     true, false},
    {ChannelKind::kEvents, ChannelSource::kEvent, "events", "ddmr::telemetry::Event", true, false},
    {ChannelKind::kOdometry, ChannelSource::kRobotState, "odom", "nav_msgs/msg/Odometry", false,
     false},
    {ChannelKind::kReferencePose, ChannelSource::kRobotState, "reference_pose",
     "geometry_msgs/msg/PoseStamped", false, false},
    {ChannelKind::kPath, ChannelSource::kPath, "path", "nav_msgs/msg/Path", false, true},
    {ChannelKind::kTransforms, ChannelSource::kRobotState, "tf", "tf2_msgs/msg/TFMessage", false,
     false},
    {ChannelKind::kWheels, ChannelSource::kRobotState, "wheels", "sensor_msgs/msg/JointState",
     false, false},
    {ChannelKind::kDiagnostics, ChannelSource::kLoopStats, "diagnostics",
     "diagnostic_msgs/msg/DiagnosticArray", false, false},
}};

const KindRow& row(ChannelKind kind) {
  return kRows[static_cast<std::size_t>(kind)];
}

}  // namespace

std::string body_frame(std::string_view robot_id) {
  std::string frame(robot_id);
  frame += "/base_link";
  return frame;
}

std::string_view topic_suffix(ChannelKind kind) {
  return row(kind).suffix;
}

std::string channel_topic(std::string_view robot_id, ChannelKind kind) {
  std::string topic = "/";
  topic += robot_id;
  topic += '/';
  topic += row(kind).suffix;
  return topic;
}

std::vector<ChannelSpec> robot_channels(std::string_view robot_id) {
  std::vector<ChannelSpec> channels;
  channels.reserve(kRows.size());
  for (const KindRow& r : kRows) {
    channels.push_back(ChannelSpec{
        .kind = r.kind,
        .source = r.source,
        .topic = channel_topic(robot_id, r.kind),
        .message_encoding = "cdr",
        .schema_name = r.schema_name,
        .schema_encoding = r.omgidl ? "omgidl" : "ros2msg",
        .schema = r.omgidl ? telemetry_idl() : ros2msg_schema(r.schema_name),
        .latched = r.latched,
    });
  }
  return channels;
}

}  // namespace ddmr::foxglove
