#include "ddmr/telemetry/ros2_messages.hpp"

#include <cmath>

namespace ddmr::telemetry {

builtin_interfaces::msg::dds_::Time_ ros2_time(std::uint64_t stamp_ns) {
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(static_cast<std::int32_t>(stamp_ns / 1'000'000'000u));
  t.nanosec(static_cast<std::uint32_t>(stamp_ns % 1'000'000'000u));
  return t;
}

geometry_msgs::msg::dds_::Quaternion_ yaw_quaternion(double yaw_rad) {
  geometry_msgs::msg::dds_::Quaternion_ q;
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(0.5 * yaw_rad));
  q.w(std::cos(0.5 * yaw_rad));
  return q;
}

nav_msgs::msg::dds_::Odometry_ to_odometry(const runtime::StateSample& s, std::uint64_t stamp_ns,
                                           const std::string& odom_frame,
                                           const std::string& base_frame) {
  nav_msgs::msg::dds_::Odometry_ odom;
  odom.header().stamp(ros2_time(stamp_ns));
  odom.header().frame_id(odom_frame);
  odom.child_frame_id(base_frame);
  auto& pose = odom.pose().pose();
  pose.position().x(s.record.estimate.x_m);
  pose.position().y(s.record.estimate.y_m);
  pose.position().z(0.0);
  pose.orientation(yaw_quaternion(s.record.estimate.theta_rad));
  auto& twist = odom.twist().twist();
  twist.linear().x(s.record.command.v_m_s);
  twist.angular().z(s.record.command.omega_rad_s);
  return odom;
}

geometry_msgs::msg::dds_::PoseStamped_ to_reference_pose(const runtime::StateSample& s,
                                                         std::uint64_t stamp_ns,
                                                         const std::string& odom_frame) {
  geometry_msgs::msg::dds_::PoseStamped_ p;
  p.header().stamp(ros2_time(stamp_ns));
  p.header().frame_id(odom_frame);
  p.pose().position().x(s.record.reference.x_m);
  p.pose().position().y(s.record.reference.y_m);
  p.pose().orientation(yaw_quaternion(s.record.reference.theta_rad));
  return p;
}

}  // namespace ddmr::telemetry
