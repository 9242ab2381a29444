#pragma once

// Eq. 1 of the paper, both ways, with a radius per wheel (a calibrated robot's wheels differ:
// docs/calibration.md). All functions are real-time safe.

#include <algorithm>
#include <cmath>
#include <optional>

#include "ddmr/kinematics/pose.hpp"

namespace ddmr::kinematics {

struct DiffDriveGeometry {
  double wheel_radius_m = 0.0475;   ///< r: both wheels, unless a wheel has its own below
  double wheel_separation_m = 0.3;  ///< 2 l
  std::optional<double> wheel_radius_left_m{};   ///< r_L when it is not r
  std::optional<double> wheel_radius_right_m{};  ///< r_R when it is not r

  [[nodiscard]] double half_track_m() const noexcept { return 0.5 * wheel_separation_m; }
  [[nodiscard]] double left_radius_m() const noexcept {
    return wheel_radius_left_m.value_or(wheel_radius_m);
  }
  [[nodiscard]] double right_radius_m() const noexcept {
    return wheel_radius_right_m.value_or(wheel_radius_m);
  }
};

/// Eq. 1 with r_L, r_R: V_G = (r_R w2 + r_L w1) / 2, theta-dot = (r_R w2 - r_L w1) / (2 l).
/// With equal radii it is the paper's r (w2 + w1) / 2, r (w2 - w1) / (2 l), evaluated in that
/// order, so that an uncalibrated robot's results stay bit for bit what they were.
[[nodiscard]] inline Twist forward_kinematics(const DiffDriveGeometry& g,
                                              const WheelSpeeds& w) noexcept {
  const double r_left = g.left_radius_m();
  const double r_right = g.right_radius_m();
  if (r_left == r_right) {
    return {r_left * 0.5 * (w.right_rad_s + w.left_rad_s),
            r_left * (w.right_rad_s - w.left_rad_s) / g.wheel_separation_m};
  }
  const double s_left = r_left * w.left_rad_s;
  const double s_right = r_right * w.right_rad_s;
  return {0.5 * (s_right + s_left), (s_right - s_left) / g.wheel_separation_m};
}

/// Eq. 1 inverted: w1 = (V - l theta-dot) / r_L, w2 = (V + l theta-dot) / r_R.
[[nodiscard]] inline WheelSpeeds inverse_kinematics(const DiffDriveGeometry& g,
                                                    const Twist& t) noexcept {
  const double l = g.half_track_m();
  return {(t.v_m_s - l * t.omega_rad_s) / g.left_radius_m(),
          (t.v_m_s + l * t.omega_rad_s) / g.right_radius_m()};
}

/// Scales both wheels by one factor so that neither exceeds max_rad_s: the path's
/// curvature is kept and only the speed along it drops. Returns true when it scaled.
inline bool saturate_wheel_speeds(WheelSpeeds& w, double max_rad_s) noexcept {
  const double peak = std::max(std::abs(w.left_rad_s), std::abs(w.right_rad_s));
  if (!(peak > max_rad_s)) {
    return false;
  }
  const double scale = max_rad_s / peak;
  w.left_rad_s *= scale;
  w.right_rad_s *= scale;
  return true;
}

}  // namespace ddmr::kinematics
