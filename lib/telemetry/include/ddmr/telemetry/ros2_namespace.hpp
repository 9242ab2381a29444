#pragma once

// Each robot's ROS 2 topics and frames under its own namespace, as ROS 2 multi-robot set-ups
// put them: `/<ns>/odom` (DDS topic `rt/<ns>/odom`), frames `<ns>/odom` and `<ns>/base_link`.
// The namespace is the robot id when the id is a valid ROS 2 name token (letters, digits and
// single underscores, not starting with a digit: the ROS 2 design article "Topic and Service
// names", as rmw_validate_namespace checks it); a robot id may also hold `-` and `.` and begin
// with a digit (scenario/robot_id.hpp), so those are mapped: every `-` and `.` becomes `_`, a
// run of `_` one `_`, and a leading digit gets a `_` before it ("robot-01" is "robot_01").
// Two ids that map to one namespace (robot-01, robot.01) share its topics: name robots apart.

#include <cstddef>
#include <string>
#include <string_view>

#include "ddmr/telemetry/topics.hpp"

namespace ddmr::telemetry {

/// ROS 2's longest topic name (rmw's RMW_TOPIC_MAX_NAME_LENGTH, 255 less the 8 bytes of the
/// DDS prefixes it keeps room for).
inline constexpr std::size_t kRos2TopicMaxLength = 247;

/// The robot id as a ROS 2 namespace token (above). `robot_id` must be a valid robot id.
[[nodiscard]] std::string ros2_namespace(std::string_view robot_id);

/// The DDS name of a kRos2 topic for this robot: the row's `rt/<robot_id>/odom` with the
/// namespace in place of `<robot_id>`. Any other row's name unchanged.
[[nodiscard]] std::string topic_name(const TopicSpec& t, std::string_view robot_id);

/// `<ns>/<frame>`: "base_link" of robot-01 is "robot_01/base_link".
[[nodiscard]] std::string ros2_frame(std::string_view robot_id, std::string_view frame);

/// Empty when the robot's ROS 2 names fit ROS 2's length limit, else why not (a robot id of
/// more than about 230 characters), for an error at start-up with telemetry.ros2_compat.
[[nodiscard]] std::string ros2_names_problem(std::string_view robot_id);

}  // namespace ddmr::telemetry
