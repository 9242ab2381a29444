#pragma once

// Eq. 3-4: the tracking error in the robot frame. Real-time safe.

#include <cmath>

#include "ddmr/kinematics/angle.hpp"
#include "ddmr/kinematics/pose.hpp"

namespace ddmr::kinematics {

struct TrackingError {
  double x_m = 0.0;        ///< e_xr: along the robot's heading
  double y_m = 0.0;        ///< e_yr: to the robot's left
  double theta_rad = 0.0;  ///< e_thetar, wrapped to (-pi, pi]
  /// e = sqrt(e_x^2 + e_y^2), the same in the world and robot frames (eq. 14).
  [[nodiscard]] double distance_m() const noexcept { return std::hypot(x_m, y_m); }
};

/// e_r = R(theta)^T (q_d - q).
[[nodiscard]] inline TrackingError tracking_error(const Pose2& desired,
                                                  const Pose2& actual) noexcept {
  const double dx = desired.x_m - actual.x_m;
  const double dy = desired.y_m - actual.y_m;
  const double c = std::cos(actual.theta_rad);
  const double s = std::sin(actual.theta_rad);
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(desired.theta_rad - actual.theta_rad)};
}

}  // namespace ddmr::kinematics
