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

void fill_pose_covariance(std::array<double, 36>& out, const estimation::PoseCovariance& c) {
  // Row-major over (x, y, z, rot_x, rot_y, rot_z): element (i, j) at 6 i + j.
  out.fill(0.0);
  out[0] = c.xx_m2;
  out[1] = out[6] = c.xy_m2;
  out[7] = c.yy_m2;
  out[5] = out[30] = c.x_theta_m_rad;
  out[11] = out[31] = c.y_theta_m_rad;
  out[35] = c.theta_theta_rad2;
  // z, roll and pitch are not estimated (a planar robot): a large variance, so that a fusing
  // consumer gives them no weight, rather than 0 (certainty).
  out[14] = out[21] = out[28] = kUnestimatedVariance;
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
  fill_pose_covariance(odom.pose().covariance(), s.record.estimate_covariance);
  auto& twist = odom.twist().twist();
  twist.linear().x(s.record.command.v_m_s);
  twist.angular().z(s.record.command.omega_rad_s);
  // The twist is the command, not a measurement: its covariance is unknown, -1 in element 0
  // (the convention of sensor_msgs/Imu's comment for "no estimate").
  odom.twist().covariance().fill(0.0);
  odom.twist().covariance()[0] = -1.0;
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
