#pragma once

// The robot's state from what it really measures: odometry from encoder-count deltas
// (exact arc integration, each wheel its own radius: RobotDescription::control_geometry()), with
// the heading pulled towards the IMU yaw by a complementary filter, or (estimator.kind: filter)
// fused with it by an extended Kalman filter that also learns the IMU's drift and the wheels'
// radius mismatch (pose_filter.hpp). Real-time safe after construction.

#include <cstdint>

#include "ddmr/estimation/dead_reckoning_covariance.hpp"
#include "ddmr/estimation/estimate_health.hpp"
#include "ddmr/estimation/innovation_monitor.hpp"
#include "ddmr/estimation/pose_covariance.hpp"
#include "ddmr/estimation/pose_filter.hpp"
#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/kinematics/pose.hpp"
#include "ddmr/kinematics/robot_description.hpp"

namespace ddmr::estimation {

struct EstimatorConfig {
  enum class Kind { kComplementary, kFilter };
  /// Time constant of the yaw fusion: the odometry heading converges to the IMU's with this
  /// time constant. 0 trusts the IMU alone; a negative value ignores it (pure odometry).
  double yaw_fusion_time_constant_s = 30.0;
  Kind kind = Kind::kComplementary;
  PoseFilterConfig filter{};         ///< kind: filter
  InnovationMonitorConfig health{};  ///< kind: filter, its innovation checks
  /// The robot stands still this long after the first reading, before the motion, so that
  /// the filter learns the gyro's bias (docs/estimation.md). YAML: estimator.rest_s.
  double rest_s = 0.0;
  /// The radius-asymmetry prior of a robot with robot.calibrated (the filter's otherwise).
  static constexpr double kCalibratedAsymmetryPrior = 0.005;
};

struct EstimatorInput {
  double t_s = 0.0;
  std::int64_t left_counts = 0;
  std::int64_t right_counts = 0;
  double imu_yaw_rad = 0.0;
  bool imu_valid = true;
  double imu_yaw_rate_rad_s = 0.0;  ///< the gyro's rate at t_s (its bias included)
};

struct EstimatedState {
  kinematics::Pose2 pose;
  kinematics::Twist twist;               ///< from the last count deltas
  kinematics::WheelSpeeds wheel_speeds;  ///< measured, from the last count deltas
  /// Of `pose`, every update: the filter's own (kind: filter), else dead reckoning's
  /// (dead_reckoning_covariance.hpp). Zero at reset (a known start) but for the quantisation.
  PoseCovariance pose_covariance;
  EstimateHealth health;  ///< kind: filter; always ok for the complementary
};

class OdometryEstimator {
 public:
  OdometryEstimator(const kinematics::RobotDescription& robot,
                    const EstimatorConfig& config) noexcept
      : geometry_(robot.control_geometry()),
        counts_per_rev_(robot.encoder_counts_per_rev),
        config_(config),
        filter_(geometry_, with_resolution(config.filter, robot.encoder_counts_per_rev),
                robot.calibrated ? EstimatorConfig::kCalibratedAsymmetryPrior
                                 : config.filter.wheel_asymmetry_prior),
        dead_reckoning_(config.filter.wheel_slip_fraction, count_m(geometry_.left_radius_m()),
                        count_m(geometry_.right_radius_m()), geometry_.half_track_m()),
        monitor_(config.health) {}

  /// Start at a known pose. The first reading's counts and IMU yaw become the zero
  /// references (the IMU's yaw frame is aligned to `pose.theta_rad`). Real-time safe.
  void reset(const kinematics::Pose2& pose, const EstimatorInput& first) noexcept;

  /// Fold in one reading: the count deltas since the previous one, however long ago it was
  /// (across a link outage the whole displacement arrives at once, as one arc). A reading
  /// with t_s not after the previous one only updates the pose (no speed estimate). The IMU
  /// yaw is the IMU's own (it survives a board reset), so its frame is aligned once, at
  /// reset(). Real-time safe.
  const EstimatedState& update(const EstimatorInput& in) noexcept;

  [[nodiscard]] const EstimatedState& state() const noexcept { return state_; }
  /// The filter (kind: filter): its state and covariance.
  [[nodiscard]] const PoseFilter& filter() const noexcept { return filter_; }

  /// The state carried forward by `age_s` seconds at the last measured twist (capped at
  /// kMaxExtrapolation_s), for a control period whose newest frame is that old; its covariance
  /// is carried along that motion (the heading's variance spreads into position) with no noise
  /// added. The stored state is unchanged. Real-time safe.
  [[nodiscard]] EstimatedState extrapolated(double age_s) const noexcept;
  static constexpr double kMaxExtrapolation_s = 0.1;

 private:
  static PoseFilterConfig with_resolution(PoseFilterConfig f, double counts_per_rev) noexcept {
    f.encoder_counts_per_rev = counts_per_rev;
    return f;
  }
  void update_filter(const EstimatorInput& in, double d_left_rad, double d_right_rad) noexcept;
  void report_covariance() noexcept;
  [[nodiscard]] double count_m(double radius_m) const noexcept;
  void correct_filter(const EstimatorInput& in, double dt_s) noexcept;

  kinematics::DiffDriveGeometry geometry_;
  double counts_per_rev_;
  EstimatorConfig config_;
  PoseFilter filter_;
  DeadReckoningCovariance dead_reckoning_;  ///< kinds without a covariance of their own
  InnovationMonitor monitor_;
  EstimatedState state_;
  EstimatorInput last_;
  double imu_offset_rad_ = 0.0;
};

}  // namespace ddmr::estimation
