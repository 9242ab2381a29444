#pragma once

// The wheel radii, the wheel separation and the IMU's drift from a calibration record and
// the hand-measured lengths of its straight legs, by weighted least squares (Gauss-Newton),
// with their covariance from the residuals (docs/calibration.md, "The math").
//
// Every interval between two yaw windows gives one equation, the IMU's turn against the
// wheels' (phi: the wheel angles turned, from the counts):
//     yaw_b - yaw_a = (r_R phi_R - r_L phi_L) / b + drift (t_b - t_a)
// (within a stop the phis are 0: the drift alone), and every straight leg one more, its
// measured length against the chord of the arc the wheels rolled:
//     length = |r_L phi_L + r_R phi_R| / 2 * sinc(turn / 2),  turn = (r_R phi_R - r_L phi_L) / b.
// Each is weighted by its standard deviation: the IMU's scatter at the stops, measured, and
// the tape's, stated; a group of equations whose residuals scatter more (wheel slip between
// the stops) is weighted down to match. Start-up or offline only (allocates).

#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "ddmr/calibration/calibration_record.hpp"
#include "ddmr/kinematics/diff_drive.hpp"

namespace ddmr::calibration {

struct FitOptions {
  double length_sigma_m = 0.002;  ///< one hand-measured leg length (tape and marks)
  /// A yaw window's mean is never trusted closer than this (an IMU without noise, the ideal
  /// plant's, would otherwise weigh infinitely).
  double yaw_sigma_floor_rad = 1e-6;
  kinematics::DiffDriveGeometry initial;  ///< where the iteration starts: the robot as built
  /// A stop where a wheel's count changed by more than this while it was recorded is refused
  /// (one count of jitter on an edge is normal).
  long long max_count_spread = 2;
  int max_iterations = 50;
};

/// The equations come in three groups, each with a noise of its own.
enum class EquationGroup { kStopYaw = 0, kLegYaw = 1, kLegLength = 2 };

struct GeometryEstimate {
  enum Parameter { kLeftRadius = 0, kRightRadius = 1, kSeparation = 2, kYawDrift = 3 };
  Eigen::Vector4d value = Eigen::Vector4d::Zero();  ///< r_L (m), r_R (m), b (m), drift (rad/s)
  /// Of `value`: (J^T W J)^-1 with each group's weight as the residuals showed it
  /// (noise_scale): the standard errors from the residuals.
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  /// Per group (indexed by EquationGroup: stops' yaw, legs' yaw, legs' lengths): how much
  /// more its residuals scattered than its stated noise (the IMU's measured scatter, the
  /// tape's sigma), at least 1; the group was weighted with its noise times this.
  std::array<double, 3> noise_scale{1.0, 1.0, 1.0};
  double residual_scale = 0.0;  ///< sqrt(weighted sum of squares / degrees of freedom), final
  int equations = 0;
  int degrees_of_freedom = 0;
  int iterations = 0;  ///< Gauss-Newton steps in all, over the reweightings

  [[nodiscard]] double std_error(Parameter p) const;
  /// r_R / r_L and its standard error, to first order with the radii's correlation: the legs'
  /// lengths scale both radii together, so their ratio (what makes a robot curve) is known
  /// far better than either.
  [[nodiscard]] std::pair<double, double> radius_ratio() const;
  /// The radii and separation as a calibrated geometry (both radii set).
  [[nodiscard]] kinematics::DiffDriveGeometry geometry() const;
};

/// `leg_lengths_m` has one measured length per straight leg, in the record's order.
/// Throws std::invalid_argument when the record cannot determine the geometry (a stop
/// without IMU samples or with a wheel turning, the wrong number of lengths, no straight or
/// no spin) and std::runtime_error when the iteration does not converge.
[[nodiscard]] GeometryEstimate fit_geometry(const CalibrationRecord& record,
                                            const std::vector<double>& leg_lengths_m,
                                            const FitOptions& options);

}  // namespace ddmr::calibration
