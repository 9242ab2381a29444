#include "ddmr/foxglove/channel_encoder.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "ddmr/telemetry/gen/ros2_msgs.h"
#include "ddmr/telemetry/ros2_messages.hpp"

namespace ddmr::foxglove {
namespace {

using telemetry::LoopStats;
using telemetry::RobotState;

// Exactly as a DDS writer serializes a sample (its PubSubType): the encapsulation, then the
// body aligned from the byte after it.
template <class T>
void serialize(const T& msg, CdrBuffer& out) {
  out.resize(4 + T::getCdrSerializedSize(msg));
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), out.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  msg.serialize(cdr);
  out.resize(cdr.getSerializedDataLength());
}

std_msgs::msg::dds_::Header_ header(std::uint64_t stamp_ns, std::string frame_id) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp(telemetry::ros2_time(stamp_ns));
  h.frame_id(std::move(frame_id));
  return h;
}

geometry_msgs::msg::dds_::Pose_ planar_pose(double x_m, double y_m, double theta_rad) {
  geometry_msgs::msg::dds_::Pose_ pose;
  pose.position().x(x_m);
  pose.position().y(y_m);
  pose.orientation(telemetry::yaw_quaternion(theta_rad));
  return pose;
}

diagnostic_msgs::msg::dds_::KeyValue_ key_value(std::string key, std::string value) {
  diagnostic_msgs::msg::dds_::KeyValue_ kv;
  kv.key(std::move(key));
  kv.value(std::move(value));
  return kv;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

const char* link_state_name(telemetry::LinkState s) {
  switch (s) {
    case telemetry::LINK_STATE_CONNECTING:
      return "connecting";
    case telemetry::LINK_STATE_AWAITING_HELLO:
      return "awaiting the board's HELLO";
    case telemetry::LINK_STATE_ACTIVE:
      return "active";
    case telemetry::LINK_STATE_REFUSED:
      return "refused";
  }
  return "unknown";
}

diagnostic_msgs::msg::dds_::DiagnosticStatus_ link_status(const LoopStats& s) {
  diagnostic_msgs::msg::dds_::DiagnosticStatus_ status;
  const auto state = s.link_state();
  const DiagnosticLevel level = state == telemetry::LINK_STATE_ACTIVE    ? DiagnosticLevel::kOk
                                : state == telemetry::LINK_STATE_REFUSED ? DiagnosticLevel::kError
                                                                         : DiagnosticLevel::kWarn;
  status.level(static_cast<std::uint8_t>(level));
  status.name(s.robot_id() + "/link");
  std::string message = link_state_name(state);
  if (s.link_error().size() > 0) {
    message += ": ";
    message += s.link_error().to_string();
  }
  status.message(std::move(message));
  status.hardware_id(s.robot_id());
  auto& v = status.values();
  v.push_back(key_value("link_faults", std::to_string(s.link_faults())));
  v.push_back(key_value("crc_errors", std::to_string(s.crc_errors())));
  v.push_back(key_value("sequence_gaps", std::to_string(s.sequence_gaps())));
  v.push_back(key_value("reconnects", std::to_string(s.reconnects())));
  v.push_back(key_value("board_restarts", std::to_string(s.board_restarts())));
  v.push_back(key_value("dropped_reports", std::to_string(s.dropped_reports())));
  v.push_back(key_value("board_boot_id", std::to_string(s.board_boot_id())));
  v.push_back(key_value("link_event", s.link_event().to_string()));
  return status;
}

diagnostic_msgs::msg::dds_::DiagnosticStatus_ loop_status(const LoopStats& s) {
  diagnostic_msgs::msg::dds_::DiagnosticStatus_ status;
  const bool dropped =
      s.sensor_drops() + s.command_drops() + s.telemetry_drops() + s.dds_drops() > 0;
  const bool warn = s.overruns() > 0 || dropped;
  status.level(static_cast<std::uint8_t>(warn ? DiagnosticLevel::kWarn : DiagnosticLevel::kOk));
  status.name(s.robot_id() + "/loop");
  status.message("wake-up p99 " + number(s.wake_p99_us()) + " us, " + std::to_string(s.overruns()) +
                 " overruns" + (dropped ? ", drops" : ""));
  status.hardware_id(s.robot_id());
  auto& v = status.values();
  v.push_back(key_value("cycles", std::to_string(s.cycles())));
  v.push_back(key_value("overruns", std::to_string(s.overruns())));
  v.push_back(key_value("wake_p50_us", number(s.wake_p50_us())));
  v.push_back(key_value("wake_p99_us", number(s.wake_p99_us())));
  v.push_back(key_value("wake_p999_us", number(s.wake_p999_us())));
  v.push_back(key_value("wake_max_us", number(s.wake_max_us())));
  v.push_back(key_value("exec_p99_us", number(s.exec_p99_us())));
  v.push_back(key_value("exec_max_us", number(s.exec_max_us())));
  v.push_back(key_value("sensor_drops", std::to_string(s.sensor_drops())));
  v.push_back(key_value("command_drops", std::to_string(s.command_drops())));
  v.push_back(key_value("telemetry_drops", std::to_string(s.telemetry_drops())));
  v.push_back(key_value("dds_drops", std::to_string(s.dds_drops())));
  v.push_back(key_value("rejected_samples", std::to_string(s.rejected_samples())));
  return status;
}

}  // namespace

void encode_state(const RobotState& state, CdrBuffer& out) {
  serialize(state, out);
}
void encode_loop_stats(const LoopStats& stats, CdrBuffer& out) {
  serialize(stats, out);
}
void encode_event(const telemetry::Event& event, CdrBuffer& out) {
  serialize(event, out);
}

void encode_odometry(const RobotState& s, CdrBuffer& out) {
  nav_msgs::msg::dds_::Odometry_ odom;
  odom.header(header(s.stamp_ns(), std::string(kWorldFrame)));
  odom.child_frame_id(body_frame(s.robot_id()));
  odom.pose().pose(planar_pose(s.x_m(), s.y_m(), s.theta_rad()));
  // The covariance as the ROS 2 topic gives it (ros2_messages.hpp): the estimate's x, y, yaw,
  // a large variance on what a planar robot does not estimate; the twist is the command, its
  // covariance unknown (-1 in element 0).
  telemetry::fill_pose_covariance(
      odom.pose().covariance(),
      estimation::PoseCovariance{s.cov_xx_m2(), s.cov_xy_m2(), s.cov_yy_m2(), s.cov_x_theta_m_rad(),
                                 s.cov_y_theta_m_rad(), s.cov_theta_theta_rad2()});
  odom.twist().twist().linear().x(s.v_m_s());
  odom.twist().twist().angular().z(s.omega_rad_s());
  odom.twist().covariance()[0] = -1.0;
  serialize(odom, out);
}

void encode_reference_pose(const RobotState& s, CdrBuffer& out) {
  geometry_msgs::msg::dds_::PoseStamped_ pose;
  pose.header(header(s.stamp_ns(), std::string(kWorldFrame)));
  pose.pose(planar_pose(s.ref_x_m(), s.ref_y_m(), s.ref_theta_rad()));
  serialize(pose, out);
}

void encode_transforms(const RobotState& s, CdrBuffer& out) {
  geometry_msgs::msg::dds_::TransformStamped_ t;
  t.header(header(s.stamp_ns(), std::string(kWorldFrame)));
  t.child_frame_id(body_frame(s.robot_id()));
  t.transform().translation().x(s.x_m());
  t.transform().translation().y(s.y_m());
  t.transform().rotation(telemetry::yaw_quaternion(s.theta_rad()));
  tf2_msgs::msg::dds_::TFMessage_ tf;
  tf.transforms().push_back(std::move(t));
  serialize(tf, out);
}

void encode_wheels(const RobotState& s, CdrBuffer& out) {
  sensor_msgs::msg::dds_::JointState_ joints;
  joints.header(header(s.stamp_ns(), body_frame(s.robot_id())));
  for (std::string_view name : kWheelJoints)
    joints.name().emplace_back(name);
  joints.velocity() = {s.wheel_left_rad_s(), s.wheel_right_rad_s(), s.wheel_left_cmd_rad_s(),
                       s.wheel_right_cmd_rad_s()};
  serialize(joints, out);
}

void encode_diagnostics(const LoopStats& stats, CdrBuffer& out) {
  diagnostic_msgs::msg::dds_::DiagnosticArray_ array;
  array.header(header(stats.stamp_ns(), ""));
  array.status().push_back(link_status(stats));
  array.status().push_back(loop_status(stats));
  serialize(array, out);
}

void encode_path(std::span<const PathPose> poses, std::uint64_t stamp_ns, CdrBuffer& out) {
  nav_msgs::msg::dds_::Path_ path;
  path.header(header(stamp_ns, std::string(kWorldFrame)));
  path.poses().reserve(poses.size());
  for (const PathPose& p : poses) {
    geometry_msgs::msg::dds_::PoseStamped_ pose;
    pose.header(path.header());
    pose.pose(planar_pose(p.x_m, p.y_m, p.theta_rad));
    path.poses().push_back(std::move(pose));
  }
  serialize(path, out);
}

void encode_from_state(ChannelKind kind, const RobotState& state, CdrBuffer& out) {
  switch (kind) {
    case ChannelKind::kState:
      return encode_state(state, out);
    case ChannelKind::kOdometry:
      return encode_odometry(state, out);
    case ChannelKind::kReferencePose:
      return encode_reference_pose(state, out);
    case ChannelKind::kTransforms:
      return encode_transforms(state, out);
    case ChannelKind::kWheels:
      return encode_wheels(state, out);
    default:
      break;
  }
  throw std::invalid_argument("channel /" + std::string(topic_suffix(kind)) +
                              " is not made from a RobotState");
}

void encode_from_stats(ChannelKind kind, const LoopStats& stats, CdrBuffer& out) {
  switch (kind) {
    case ChannelKind::kLoopStats:
      return encode_loop_stats(stats, out);
    case ChannelKind::kDiagnostics:
      return encode_diagnostics(stats, out);
    default:
      break;
  }
  throw std::invalid_argument("channel /" + std::string(topic_suffix(kind)) +
                              " is not made from a LoopStats");
}

}  // namespace ddmr::foxglove
