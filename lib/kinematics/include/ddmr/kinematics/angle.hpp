#pragma once

#include <cmath>
#include <numbers>

namespace ddmr::kinematics {

/// The angle wrapped to (-pi, pi]. Real-time safe.
[[nodiscard]] inline double wrap_angle(double angle_rad) noexcept {
  double r = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (r <= -std::numbers::pi) {
    r += 2.0 * std::numbers::pi;
  }
  return r;
}

}  // namespace ddmr::kinematics
