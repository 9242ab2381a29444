#pragma once

// A sample as the CDR bytes of each Foxglove channel (channel_spec.hpp) that is made from
// it: what `ddmr monitor --foxglove` sends and what an MCAP recording stores, from the
// telemetry types DDS carries (the monitor receives them, the robot's telemetry thread builds
// them to publish). Each encoder overwrites `out` with one whole message: the CDR
// encapsulation header (00 01 00 00, little-endian) and the body, as a DDS payload. `out`'s
// capacity is reused: once it has grown to the largest message, encoding allocates nothing
// for ddmr's own types (the ROS 2 messages build a small message object first). Thread-safe
// (no shared state).
//
// The ROS 2 messages: frames kWorldFrame ("odom") and body_frame(robot_id); header stamps
// are the sample's stamp_ns (the publisher's CLOCK_REALTIME).

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "ddmr/foxglove/channel_spec.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::foxglove {

using CdrBuffer = std::vector<std::uint8_t>;

/// kState, kLoopStats, kEvents: the sample itself, every field, as its omgidl schema says.
void encode_state(const telemetry::RobotState& state, CdrBuffer& out);
void encode_loop_stats(const telemetry::LoopStats& stats, CdrBuffer& out);
void encode_event(const telemetry::Event& event, CdrBuffer& out);

/// kOdometry: the estimate (x_m, y_m, theta_rad) in "odom", child body_frame; the twist is
/// the commanded one (v_m_s, omega_rad_s) in the body frame. Covariances are zero (unknown).
void encode_odometry(const telemetry::RobotState& state, CdrBuffer& out);
/// kReferencePose: ref_x_m, ref_y_m, ref_theta_rad in "odom".
void encode_reference_pose(const telemetry::RobotState& state, CdrBuffer& out);
/// kTransforms: one transform, "odom" -> body_frame, the estimate.
void encode_transforms(const telemetry::RobotState& state, CdrBuffer& out);

/// kWheels' joint names, in the order of its velocities (rad/s); position and effort empty.
inline constexpr std::array<std::string_view, 4> kWheelJoints{"wheel_left", "wheel_right",
                                                              "wheel_left_cmd", "wheel_right_cmd"};
/// kWheels: wheel_left_rad_s, wheel_right_rad_s (measured), then the commanded ones; frame
/// body_frame.
void encode_wheels(const telemetry::RobotState& state, CdrBuffer& out);

/// DiagnosticStatus levels (diagnostic_msgs/msg/DiagnosticStatus).
enum class DiagnosticLevel : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };
/// kDiagnostics: two statuses, "<id>/link" (OK when the link is active, WARN while it
/// connects or awaits the board's HELLO, ERROR when refused; the message is the state and
/// the last error; the counters as values) and "<id>/loop" (WARN once any cycle overran or
/// any queue or DDS sample was dropped; the percentiles and counters as values); hardware_id
/// the robot id, frame "" (diagnostics have none).
void encode_diagnostics(const telemetry::LoopStats& stats, CdrBuffer& out);

/// One pose of the desired path.
struct PathPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};
/// kPath: the poses in "odom", each stamped stamp_ns as the path (a path has no time of its
/// own here).
void encode_path(std::span<const PathPose> poses, std::uint64_t stamp_ns, CdrBuffer& out);

/// The message of a channel whose source is kRobotState (kState, kOdometry, kReferencePose,
/// kTransforms, kWheels), or kLoopStats (kLoopStats, kDiagnostics). Throws
/// std::invalid_argument for a channel of another source.
void encode_from_state(ChannelKind kind, const telemetry::RobotState& state, CdrBuffer& out);
void encode_from_stats(ChannelKind kind, const telemetry::LoopStats& stats, CdrBuffer& out);

}  // namespace ddmr::foxglove
