#include "ddmr/trajectory/turn_in_place.hpp"

#include <algorithm>
#include <cmath>

#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {

TurnInPlace::TurnInPlace(double angle_rad, double omega_max_rad_s, double alpha_max_rad_s2) {
  if (!(omega_max_rad_s > 0.0) || !std::isfinite(omega_max_rad_s) || !(alpha_max_rad_s2 > 0.0) ||
      !std::isfinite(alpha_max_rad_s2) || !std::isfinite(angle_rad)) {
    throw CurveError("a turn in place needs a finite angle and positive, finite rate limits");
  }
  sign_ = angle_rad < 0.0 ? -1.0 : 1.0;
  angle_ = std::abs(angle_rad);
  alpha_ = alpha_max_rad_s2;
  // Accelerating to omega_max and back turns omega_max^2 / alpha; a shorter turn peaks
  // at sqrt(angle alpha).
  peak_ = std::min(omega_max_rad_s, std::sqrt(angle_ * alpha_));
  ramp_s_ = peak_ / alpha_;
  cruise_s_ = peak_ > 0.0 ? std::max(0.0, angle_ / peak_ - ramp_s_) : 0.0;
}

double TurnInPlace::angle_at(double t) const noexcept {
  if (!(t > 0.0)) {
    return 0.0;
  }
  const double end = duration_s();
  if (t >= end) {
    return sign_ * angle_;
  }
  double a = 0.0;
  if (t < ramp_s_) {
    a = 0.5 * alpha_ * t * t;
  } else if (t < ramp_s_ + cruise_s_) {
    a = 0.5 * peak_ * ramp_s_ + peak_ * (t - ramp_s_);
  } else {
    const double left = end - t;
    a = angle_ - 0.5 * alpha_ * left * left;
  }
  return sign_ * std::clamp(a, 0.0, angle_);
}

double TurnInPlace::rate_at(double t) const noexcept {
  const double end = duration_s();
  if (!(t > 0.0) || t >= end) {
    return 0.0;
  }
  const double rate = std::min({peak_, alpha_ * t, alpha_ * (end - t)});
  return sign_ * rate;
}

}  // namespace ddmr::trajectory
