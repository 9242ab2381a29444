#pragma once

// The schema texts of the Foxglove channels. ddmr's own types: the whole of
// lib/telemetry/idl/ddmr_telemetry.idl (OMG IDL; an `omgidl` schema names its type
// "ddmr::telemetry::RobotState" in it), embedded at build time, so a field added there is
// in the schema with nothing else to change. The ROS 2 types: the .msg definitions as
// foxglove_bridge sends a `ros2msg` schema, the message's own text, then each type it uses
// after a line of 80 '=' and "MSG: pkg/Type".

#include <string_view>

namespace ddmr::foxglove {

/// ddmr_telemetry.idl, byte for byte (generated from the file at build time).
[[nodiscard]] std::string_view telemetry_idl();

/// The `ros2msg` schema of "nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped",
/// "nav_msgs/msg/Path", "tf2_msgs/msg/TFMessage", "sensor_msgs/msg/JointState" or
/// "diagnostic_msgs/msg/DiagnosticArray" (static storage). Throws std::invalid_argument
/// naming any other type.
[[nodiscard]] std::string_view ros2msg_schema(std::string_view schema_name);

}  // namespace ddmr::foxglove
