#pragma once

// The position's uncertainty ellipse of a pose covariance: the eigen-decomposition of its
// 2x2 (x, y) block in closed form, scaled to `sigmas` standard deviations. What the summary
// prints and the web view draws (monitor.js has the same closed form).

#include "ddmr/estimation/pose_covariance.hpp"

namespace ddmr::estimation {

struct PositionEllipse {
  double major_m = 0.0;          ///< semi-axis, sigmas x sqrt(larger eigenvalue)
  double minor_m = 0.0;          ///< semi-axis, sigmas x sqrt(smaller eigenvalue)
  double major_angle_rad = 0.0;  ///< of the major axis from +x, in (-pi/2, pi/2]
};

/// A negative eigenvalue (rounding of a near-singular block) counts as 0.
[[nodiscard]] PositionEllipse position_ellipse(const PoseCovariance& c, double sigmas) noexcept;

}  // namespace ddmr::estimation
