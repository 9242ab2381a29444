#pragma once

// Eq. 1 of the paper, both ways. All functions are real-time safe.

#include <algorithm>
#include <cmath>

#include "ddmr/kinematics/pose.hpp"

namespace ddmr::kinematics {

struct DiffDriveGeometry {
  double wheel_radius_m = 0.0475;   ///< r
  double wheel_separation_m = 0.3;  ///< 2 l
  [[nodiscard]] double half_track_m() const noexcept { return 0.5 * wheel_separation_m; }
};

/// Eq. 1: V_G = r (w2 + w1) / 2, theta-dot = r (w2 - w1) / (2 l).
[[nodiscard]] inline Twist forward_kinematics(const DiffDriveGeometry& g,
                                              const WheelSpeeds& w) noexcept {
  return {g.wheel_radius_m * 0.5 * (w.right_rad_s + w.left_rad_s),
          g.wheel_radius_m * (w.right_rad_s - w.left_rad_s) / g.wheel_separation_m};
}

/// Eq. 1 inverted: w1 = (V - l theta-dot) / r, w2 = (V + l theta-dot) / r.
[[nodiscard]] inline WheelSpeeds inverse_kinematics(const DiffDriveGeometry& g,
                                                    const Twist& t) noexcept {
  const double l = g.half_track_m();
  return {(t.v_m_s - l * t.omega_rad_s) / g.wheel_radius_m,
          (t.v_m_s + l * t.omega_rad_s) / g.wheel_radius_m};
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
