#pragma once

// A rest-to-rest rotation on the spot, as a differential drive makes at a tangent break:
// the yaw rate ramps at alpha_max up to at most omega_max and back down to zero (a
// triangle when the turn is too short to reach omega_max). Evaluation is noexcept.

namespace ddmr::trajectory {

class TurnInPlace {
 public:
  /// Turns by angle_rad (left positive; zero gives a zero-length turn). Throws CurveError
  /// when omega_max or alpha_max is not positive and finite.
  TurnInPlace(double angle_rad, double omega_max_rad_s, double alpha_max_rad_s2);

  [[nodiscard]] double duration_s() const noexcept { return 2.0 * ramp_s_ + cruise_s_; }
  [[nodiscard]] double angle_rad() const noexcept { return sign_ * angle_; }
  /// The angle turned after t (0 before the start, angle_rad() after the end).
  [[nodiscard]] double angle_at(double t_s) const noexcept;
  /// The yaw rate at t (0 outside the turn).
  [[nodiscard]] double rate_at(double t_s) const noexcept;

 private:
  double sign_ = 1.0;
  double angle_ = 0.0;  ///< |angle|
  double alpha_ = 0.0;
  double peak_ = 0.0;    ///< the largest |omega| reached
  double ramp_s_ = 0.0;  ///< time to reach the peak
  double cruise_s_ = 0.0;
};

}  // namespace ddmr::trajectory
