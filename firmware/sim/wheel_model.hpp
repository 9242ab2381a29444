// SPDX-License-Identifier: GPL-3.0-or-later (this folder links simavr; see README.md)
#ifndef DDMR_FIRMWARE_SIM_WHEEL_MODEL_HPP
#define DDMR_FIRMWARE_SIM_WHEEL_MODEL_HPP

// The harness's physics: a first-order DC motor per wheel, its x4 quadrature encoder, and
// the differential-drive kinematics that turn the two wheel speeds into the robot's pose.
// This is the ground truth the firmware and the host are checked against.

#include <cmath>
#include <cstdint>

namespace ddmr::firmware::sim {

struct MotorParams {
  double no_load_rad_s = 28.0;  ///< wheel speed at full duty (the firmware assumes 30)
  double tau_s = 0.04;          ///< mechanical time constant
};

/// tau * dw/dt = duty * no_load - w, integrated exactly over each step (duty held).
class MotorModel {
 public:
  explicit MotorModel(MotorParams p) : p_(p) {}
  void step(double duty, double dt_s) {
    const double target = duty * p_.no_load_rad_s;
    const double w0 = speed_rad_s_;
    const double decay = std::exp(-dt_s / p_.tau_s);
    speed_rad_s_ = target + (w0 - target) * decay;
    // The exact integral of the speed over the step, not a rectangle.
    angle_rad_ += target * dt_s + (w0 - target) * p_.tau_s * (1.0 - decay);
  }
  double speed_rad_s() const { return speed_rad_s_; }
  double angle_rad() const { return angle_rad_; }

 private:
  MotorParams p_;
  double speed_rad_s_ = 0.0;
  double angle_rad_ = 0.0;
};

/// The encoder's two channels for a wheel angle. Forward is A leading B, the Gray sequence
/// (A, B) = 00, 10, 11, 01 (firmware/src/quadrature.hpp). One edge per call at most: two
/// edges at the same instant would be a double step that the firmware rightly ignores.
class QuadratureEncoder {
 public:
  explicit QuadratureEncoder(std::uint32_t counts_per_rev)
      : rad_per_count_(2.0 * M_PI / counts_per_rev) {}
  /// Moves one count towards the angle; true when a channel changed.
  bool step_towards(double angle_rad) {
    const auto target = static_cast<std::int64_t>(std::floor(angle_rad / rad_per_count_));
    if (target == count_) {
      return false;
    }
    count_ += target > count_ ? 1 : -1;
    return true;
  }
  std::int64_t count() const { return count_; }
  bool a() const { return (state() & 2) != 0; }
  bool b() const { return (state() & 1) != 0; }

 private:
  std::uint8_t state() const {
    static constexpr std::uint8_t kGray[4] = {0, 2, 3, 1};
    return kGray[static_cast<std::uint64_t>(count_) & 3u];
  }
  double rad_per_count_;
  std::int64_t count_ = 0;
};

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

/// Unicycle kinematics from the two wheel speeds, midpoint heading per step.
inline void integrate_pose(Pose2& p, double left_rad_s, double right_rad_s, double wheel_radius_m,
                           double wheel_separation_m, double dt_s) {
  const double v = wheel_radius_m * (right_rad_s + left_rad_s) / 2.0;
  const double w = wheel_radius_m * (right_rad_s - left_rad_s) / wheel_separation_m;
  const double mid = p.theta_rad + 0.5 * w * dt_s;
  p.x_m += v * std::cos(mid) * dt_s;
  p.y_m += v * std::sin(mid) * dt_s;
  p.theta_rad += w * dt_s;
}

}  // namespace ddmr::firmware::sim

#endif
