#pragma once

// An extended Kalman filter over the pose, the IMU yaw's error and its drift rate (the gyro's
// bias), and the asymmetry of the two wheel radii (docs/estimation.md): the prediction is the
// encoder increments, the gyro rate corrects each increment's turn (the two see the same turn
// but for slip and the gyro's bias), the IMU yaw corrects the heading. At rest the encoders
// say "no turn" exactly, so what the IMU's yaw and rate do then is the bias; while driving a
// radius mismatch grows with the distance, the bias with time. Fixed-size Eigen, no heap:
// real-time safe after construction.

#include <Eigen/Core>

#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/kinematics/pose.hpp"

namespace ddmr::estimation {

/// The filter's noises and priors, with defaults from the parts (docs/estimation.md).
struct PoseFilterConfig {
  /// Relative noise of each wheel's distance per increment (slip, tyre compliance).
  double wheel_slip_fraction = 0.002;
  /// The std of one IMU yaw reading (the SEN0386's fused yaw: its white noise).
  double imu_yaw_noise_rad = 0.002;
  /// The std of one gyro rate reading (noise density times the square root of its bandwidth).
  double gyro_rate_noise_rad_s = 0.01;
  /// Prior std of the gyro's bias (the IMU yaw's drift rate) and its random walk (the bias
  /// stability).
  double yaw_drift_prior_rad_s = 0.0005;
  double yaw_drift_walk_rad_s_per_sqrt_s = 1e-6;
  /// Prior std of the radius asymmetry: r_L (1 + e), r_R (1 - e) against the description's
  /// radii (3 % uncalibrated; robot.calibrated narrows it), and its walk per metre driven.
  double wheel_asymmetry_prior = 0.03;
  double wheel_asymmetry_walk_per_sqrt_m = 1e-5;
  /// The encoders' resolution (robot.encoder_counts_per_rev, set by OdometryEstimator; 0:
  /// none): an increment's counts are each off by the difference of two roundings, whose
  /// variance (1/6 count^2) is in the gyro-turn innovation's.
  double encoder_counts_per_rev = 0.0;
};

/// The state: x, y, theta, the IMU yaw's error (IMU yaw = theta + it), the error's drift
/// rate (= the gyro's bias: the fused yaw integrates the gyro), the radius asymmetry.
class PoseFilter {
 public:
  static constexpr int kStates = 6;
  enum Index : int { kX = 0, kY, kTheta, kYawError, kYawDrift, kAsymmetry };
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  /// What a correction saw: the innovation, its variance and normalised square (chi-square
  /// with 1 degree of freedom when the filter is consistent).
  struct Innovation {
    double value = 0.0;
    double variance = 1.0;
    double nis = 0.0;
    double wheel_variance = 0.0;  ///< the part of `variance` from the wheels' noise (turn only)
  };

  PoseFilter(const kinematics::DiffDriveGeometry& geometry, const PoseFilterConfig& config,
             double wheel_asymmetry_prior) noexcept;

  /// A known pose, the IMU's frame aligned to it on one reading (its error 0, with that
  /// reading's noise as its variance), the priors on the rest. Real-time safe.
  void reset(const kinematics::Pose2& pose) noexcept;

  /// The motion of one increment: the wheel angles turned (rad) over `dt_s`; the wheels'
  /// distances noisy by `slip_scale` times the configured slip. Real-time safe.
  void predict(double left_rad, double right_rad, double dt_s, double slip_scale = 1.0) noexcept;

  /// The gyro's turn over the last predict()'s increment (its mean rate times dt): the
  /// increment's own wheel noise is correlated with it, so it corrects the pose as well as
  /// the bias and the asymmetry. Call right after predict(). Real-time safe.
  Innovation correct_turn(double gyro_turn_rad) noexcept;

  /// What correct_turn() would see, without correcting. Real-time safe.
  [[nodiscard]] Innovation turn_innovation(double gyro_turn_rad) const noexcept;

  /// The IMU yaw in the robot's frame (aligned at reset). Real-time safe.
  Innovation correct_yaw(double imu_yaw_rad) noexcept;

  /// What correct_yaw() would see, without correcting. Real-time safe.
  [[nodiscard]] Innovation yaw_innovation(double imu_yaw_rad) const noexcept;

  /// The heading is not what the filter believed by `jump_rad` (a push the wheels slid
  /// through): its variance is widened by jump_rad^2, and the position's by the lateral shift
  /// such a push could hide (`lateral_std_m`). The next yaw correction then takes the IMU's.
  void widen_heading(double jump_rad, double lateral_std_m) noexcept;

  [[nodiscard]] kinematics::Pose2 pose() const noexcept;
  [[nodiscard]] const Vector& state() const noexcept { return x_; }
  [[nodiscard]] const Covariance& covariance() const noexcept { return p_; }

 private:
  kinematics::DiffDriveGeometry geometry_;
  PoseFilterConfig config_;
  double asymmetry_prior_;
  Vector x_ = Vector::Zero();
  Covariance p_ = Covariance::Zero();
  // The last increment, for correct_turn(): the encoders' turn, its Jacobian on the state,
  // the wheel noise's covariance with the pose and its own variance.
  double last_turn_rad_ = 0.0;
  double last_dt_s_ = 0.0;
  Vector last_turn_h_ = Vector::Zero();
  Vector last_turn_noise_cov_ = Vector::Zero();
  double last_turn_noise_var_ = 0.0;
  double quantisation_var_ = 0.0;  // of an increment's turn, from the encoders' resolution
};

}  // namespace ddmr::estimation
