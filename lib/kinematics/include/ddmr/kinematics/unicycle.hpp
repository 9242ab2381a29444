#pragma once

// Exact integration of eq. 2 for a twist held constant over dt: the robot moves on a
// circular arc (a straight line when omega = 0). Real-time safe.

#include <cmath>

#include "ddmr/kinematics/angle.hpp"
#include "ddmr/kinematics/pose.hpp"

namespace ddmr::kinematics {

/// sin(x)/x, accurate near 0.
[[nodiscard]] inline double sinc(double x) noexcept {
  return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
}

/// Moves `pose` along the arc of length v dt and turn omega dt. The chord has length
/// v dt sinc(omega dt / 2) and points along theta + omega dt / 2.
[[nodiscard]] inline Pose2 integrate_arc(const Pose2& pose, const Twist& twist,
                                         double dt_s) noexcept {
  const double turn = twist.omega_rad_s * dt_s;
  const double chord = twist.v_m_s * dt_s * sinc(0.5 * turn);
  const double mid = pose.theta_rad + 0.5 * turn;
  return {pose.x_m + chord * std::cos(mid), pose.y_m + chord * std::sin(mid),
          wrap_angle(pose.theta_rad + turn)};
}

/// The same for a travelled distance and turn (odometry from encoder deltas).
[[nodiscard]] inline Pose2 integrate_displacement(const Pose2& pose, double distance_m,
                                                  double turn_rad) noexcept {
  return integrate_arc(pose, {distance_m, turn_rad}, 1.0);
}

}  // namespace ddmr::kinematics
