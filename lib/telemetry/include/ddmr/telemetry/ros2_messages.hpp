#pragma once

// ddmr's state as ROS 2 messages (nav_msgs/Odometry for the estimate, geometry_msgs/
// PoseStamped for the reference), in the IDL layouts of rosidl (lib/telemetry/idl).

#include <cstdint>
#include <string>

#include "ddmr/runtime/state_sample.hpp"
#include "ddmr/telemetry/gen/ros2_msgs.h"

namespace ddmr::telemetry {

/// stamp_ns (since the epoch) as builtin_interfaces/Time.
[[nodiscard]] builtin_interfaces::msg::dds_::Time_ ros2_time(std::uint64_t stamp_ns);

/// A planar yaw as a unit quaternion about z.
[[nodiscard]] geometry_msgs::msg::dds_::Quaternion_ yaw_quaternion(double yaw_rad);

/// The estimate in frame `odom_frame`, child `base_frame` (a robot's are "<ns>/odom" and
/// "<ns>/base_link", ros2_namespace.hpp); the twist is the commanded body twist.
[[nodiscard]] nav_msgs::msg::dds_::Odometry_ to_odometry(
    const runtime::StateSample& s, std::uint64_t stamp_ns, const std::string& odom_frame = "odom",
    const std::string& base_frame = "base_link");

/// The reference pose in frame `odom_frame`.
[[nodiscard]] geometry_msgs::msg::dds_::PoseStamped_ to_reference_pose(
    const runtime::StateSample& s, std::uint64_t stamp_ns, const std::string& odom_frame = "odom");

}  // namespace ddmr::telemetry
