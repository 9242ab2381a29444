#include "ddmr/telemetry/ros2_namespace.hpp"

namespace ddmr::telemetry {
namespace {

constexpr std::string_view kRobotPlaceholder = "<robot_id>";

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

}  // namespace

std::string ros2_namespace(std::string_view robot_id) {
  std::string ns;
  ns.reserve(robot_id.size() + 1);
  if (!robot_id.empty() && is_digit(robot_id.front())) {
    ns.push_back('_');
  }
  for (const char c : robot_id) {
    const char mapped = c == '-' || c == '.' ? '_' : c;
    if (mapped == '_' && !ns.empty() && ns.back() == '_') {
      continue;  // ROS 2 names never hold "__"
    }
    ns.push_back(mapped);
  }
  return ns;
}

std::string topic_name(const TopicSpec& t, std::string_view robot_id) {
  std::string name = t.name;
  if (t.family == TopicFamily::kRos2) {
    if (const std::size_t at = name.find(kRobotPlaceholder); at != std::string::npos) {
      name.replace(at, kRobotPlaceholder.size(), ros2_namespace(robot_id));
    }
  }
  return name;
}

std::string ros2_frame(std::string_view robot_id, std::string_view frame) {
  std::string name = ros2_namespace(robot_id);
  name.append("/").append(frame);
  return name;
}

std::string ros2_names_problem(std::string_view robot_id) {
  for (const TopicSpec& t : kTopics) {
    if (t.family != TopicFamily::kRos2) {
      continue;
    }
    const std::string name = topic_name(t, robot_id);
    // ROS 2 counts the name without rmw's "rt" prefix: "/<ns>/odom".
    const std::size_t length = name.size() - 2;
    if (length > kRos2TopicMaxLength) {
      return std::string("the ROS 2 topic name of robot id '") +
             std::string(robot_id.substr(0, 32)) + std::string("...' is ") +
             std::to_string(length) + " characters, more than ROS 2's " +
             std::to_string(kRos2TopicMaxLength) +
             ": give the robot a shorter telemetry.robot_id, or turn telemetry.ros2_compat off";
    }
  }
  return {};
}

}  // namespace ddmr::telemetry
