#pragma once

// ddmr's state as ROS 2 messages (nav_msgs/Odometry for the estimate, geometry_msgs/
// PoseStamped for the reference), in the IDL layouts of rosidl (lib/telemetry/idl).

#include <array>
#include <cstdint>
#include <string>

#include "ddmr/runtime/state_sample.hpp"
#include "ddmr/telemetry/gen/ros2_msgs.h"

namespace ddmr::telemetry {

/// stamp_ns (since the epoch) as builtin_interfaces/Time.
[[nodiscard]] builtin_interfaces::msg::dds_::Time_ ros2_time(std::uint64_t stamp_ns);

/// A planar yaw as a unit quaternion about z.
[[nodiscard]] geometry_msgs::msg::dds_::Quaternion_ yaw_quaternion(double yaw_rad);

/// The variance given to what a planar robot does not estimate (z, roll, pitch): 1e6 (m^2,
/// rad^2), common in planar robots' drivers, so a consumer fusing the pose ignores them.
inline constexpr double kUnestimatedVariance = 1e6;

/// `c` as geometry_msgs' 6x6 row-major covariance over (x, y, z, rot_x, rot_y, rot_z).
void fill_pose_covariance(std::array<double, 36>& out, const estimation::PoseCovariance& c);

/// The estimate in frame `odom_frame`, child `base_frame` (a robot's are "<ns>/odom" and
/// "<ns>/base_link", ros2_namespace.hpp), with its covariance (fill_pose_covariance); the
/// twist is the commanded body twist, its covariance unknown (-1 in element 0).
[[nodiscard]] nav_msgs::msg::dds_::Odometry_ to_odometry(
    const runtime::StateSample& s, std::uint64_t stamp_ns, const std::string& odom_frame = "odom",
    const std::string& base_frame = "base_link");

/// The reference pose in frame `odom_frame`.
[[nodiscard]] geometry_msgs::msg::dds_::PoseStamped_ to_reference_pose(
    const runtime::StateSample& s, std::uint64_t stamp_ns, const std::string& odom_frame = "odom");

}  // namespace ddmr::telemetry
