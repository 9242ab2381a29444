#pragma once

// The Foxglove channels of one robot (docs/foxglove.md): what `ddmr monitor --foxglove`
// advertises over the Foxglove WebSocket protocol and what an MCAP recording holds, one list
// for both. Every channel's messages are CDR (little-endian, with the 4-byte encapsulation
// header, as a DDS payload); ddmr's own types have `omgidl` schemas (the project's IDL,
// embedded at build time), the types Foxglove's panels draw `ros2msg` schemas, as
// foxglove_bridge sends them. channel_encoder.hpp turns samples into each channel's bytes.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ddmr::foxglove {

/// One per channel of a robot; also the index in the list robot_channels returns.
enum class ChannelKind : std::uint8_t {
  kState,          ///< /<id>/state: ddmr::telemetry::RobotState, every field
  kLoopStats,      ///< /<id>/loop_stats: ddmr::telemetry::LoopStats
  kEvents,         ///< /<id>/events: ddmr::telemetry::Event, the command acknowledgements too
  kOdometry,       ///< /<id>/odom: nav_msgs/msg/Odometry, the estimate and commanded twist
  kReferencePose,  ///< /<id>/reference_pose: geometry_msgs/msg/PoseStamped
  kPath,           ///< /<id>/path: nav_msgs/msg/Path, the desired path (latched)
  kTransforms,     ///< /<id>/tf: tf2_msgs/msg/TFMessage, odom -> <id>/base_link
  kWheels,         ///< /<id>/wheels: sensor_msgs/msg/JointState, measured and commanded
  kDiagnostics,    ///< /<id>/diagnostics: diagnostic_msgs/msg/DiagnosticArray, link and loop
};
inline constexpr std::size_t kChannelKinds = 9;

/// Which sample a channel's messages are made from (which encoder takes it).
enum class ChannelSource : std::uint8_t { kRobotState, kLoopStats, kEvent, kPath };

/// A channel as the Foxglove WebSocket protocol's Advertise and MCAP's Channel and Schema
/// records describe it.
struct ChannelSpec {
  ChannelKind kind;
  ChannelSource source;
  std::string topic;                  ///< "/<robot_id>/<suffix>"
  std::string_view message_encoding;  ///< "cdr"
  std::string_view schema_name;       ///< "ddmr::telemetry::RobotState", "nav_msgs/msg/Odometry"
  std::string_view schema_encoding;   ///< "omgidl" or "ros2msg"
  std::string_view schema;            ///< the schema text (static storage)
  bool latched;  ///< sent once and again to each new subscriber (the path), not a stream
};

/// The frames of the transforms and poses: every robot of a domain in one plane, the one the
/// paths are given in (a fleet's offsets set them side by side), each with its own body frame.
inline constexpr std::string_view kWorldFrame = "odom";
/// "<robot_id>/base_link".
[[nodiscard]] std::string body_frame(std::string_view robot_id);

/// "state", "loop_stats", ...: the topic's last part.
[[nodiscard]] std::string_view topic_suffix(ChannelKind kind);
/// "/<robot_id>/<suffix>". The id must be a valid robot id (scenario/robot_id.hpp; the
/// monitor checks every received one): it is not escaped.
[[nodiscard]] std::string channel_topic(std::string_view robot_id, ChannelKind kind);

/// Every channel of one robot, in ChannelKind order.
[[nodiscard]] std::vector<ChannelSpec> robot_channels(std::string_view robot_id);

}  // namespace ddmr::foxglove
