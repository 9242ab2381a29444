#pragma once

// The covariance of the odometry estimators that have none of their own (estimator.kind:
// complementary, and pure odometry): dead reckoning's first-order propagation with the
// filter's noise model, so that every estimator reports one (docs/estimation.md).
//
// Each increment's wheel distances d_L, d_R carry a relative noise (wheel_slip_fraction x |d|,
// as PoseFilterConfig's); the pose moves as one arc with the Jacobians at the midpoint
// heading. The encoder's quantisation (one count, uniform: count^2 / 12 per wheel) is not an
// increment's noise (the counts are cumulative, so it does not accumulate): it is added, bounded,
// to what is reported. The complementary blend's heading update, theta += g (imu - theta), is
// propagated as what it is, a fixed-gain correction: P_theta scaled by (1 - g)^2 plus g^2 of the
// IMU reading's variance, so the heading's variance stays bounded at about
// q tau / (2 dt) + g R / 2 (q the heading noise of one increment, tau the time constant).
// Fixed-size, no heap: real-time safe.

#include <Eigen/Core>

#include "ddmr/estimation/pose_covariance.hpp"

namespace ddmr::estimation {

class DeadReckoningCovariance {
 public:
  /// `count_left_m`, `count_right_m`: one encoder count of each wheel, as a distance.
  DeadReckoningCovariance(double wheel_slip_fraction, double count_left_m, double count_right_m,
                          double half_track_m) noexcept;

  /// A known pose: no uncertainty. Real-time safe.
  void reset() noexcept { p_.setZero(); }

  /// One increment: the wheels' distances (m) from the pose whose heading was
  /// `heading_before_rad`. Real-time safe.
  void predict(double left_m, double right_m, double heading_before_rad) noexcept;

  /// The blend's heading correction with gain `gain` (0..1) towards a yaw reading of variance
  /// `reading_variance_rad2`. Real-time safe.
  void blend_heading(double gain, double reading_variance_rad2) noexcept;

  /// The propagated covariance with the current reading's quantisation, at heading
  /// `heading_rad`. Real-time safe.
  [[nodiscard]] PoseCovariance covariance(double heading_rad) const noexcept;

 private:
  double slip_fraction_;
  double count_left_m_;
  double count_right_m_;
  double half_track_m_;
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Zero();
};

/// The 3x3 (x, y, theta) as PoseCovariance, and back.
[[nodiscard]] PoseCovariance to_pose_covariance(const Eigen::Matrix3d& p) noexcept;
[[nodiscard]] Eigen::Matrix3d to_matrix(const PoseCovariance& c) noexcept;

/// `c` carried along a motion of `distance_m` at the midpoint heading `mid_heading_rad` with no
/// noise of its own (the heading's variance spreads into position): what extrapolation does.
[[nodiscard]] PoseCovariance carried(const PoseCovariance& c, double distance_m,
                                     double mid_heading_rad) noexcept;

}  // namespace ddmr::estimation
