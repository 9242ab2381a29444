#pragma once

// The innovation checks of the pose filter (docs/estimation.md, "Estimate health"): compares
// each sensor with what the filter expected of it, decides which one to lean on, and says how
// far the estimate can be trusted (estimate_health.hpp). Real-time safe: no heap.
//
// - The gyro's turn against the wheels': the innovations' mean square over a window, less
//   what the gyro and the state explain, is the wheels' noise as it really is; its ratio to
//   the configured one (>= 1) scales the wheels' noise in the next predictions, so under slip
//   the gyro leads. Above `slip_degraded_ratio` the estimate is degraded.
// - The IMU yaw: a reading outside the gate (chi-square, 1 degree of freedom) is left out; when
//   `jump_readings` in a row are, and agree, the heading jumped (a push): the filter's heading
//   is widened and takes the IMU's, and the estimate is degraded for the rest of the run (the
//   push's lateral part was not measured by anything).
// - Lost: the 3-sigma position ellipse wider than `lost_position_m`, or the wheels' noise
//   above `lost_slip_ratio` times the configured for `lost_after_s` (a wheel off the floor).

#include <Eigen/Core>

#include "ddmr/estimation/estimate_health.hpp"
#include "ddmr/estimation/pose_filter.hpp"

namespace ddmr::estimation {

struct InnovationMonitorConfig {
  double window_s = 0.5;             ///< the mean square's time constant
  double slip_degraded_ratio = 4.0;  ///< wheels' noise seen / configured, degraded above
  double yaw_gate_nis = 16.0;        ///< a yaw reading further than 4 sigma is left out
  int jump_readings = 3;             ///< that many in a row, agreeing: a heading jump
  double push_lateral_std_m = 0.05;  ///< the lateral shift a heading jump may hide (1 sigma)
  double imu_missing_s = 0.5;        ///< no valid IMU reading for this long: degraded
  double recover_s = 1.0;            ///< a degraded cause gone this long: ok again
  double lost_position_m = 0.5;      ///< the 3-sigma ellipse's semi-major axis, lost above
  /// The wheels' noise this many times the configured for lost_after_s: their turn is not
  /// the robot's at all (a wheel off the floor, a stalled encoder): lost.
  double lost_slip_ratio = 30.0;
  double lost_after_s = 1.0;
};

class InnovationMonitor {
 public:
  enum class YawVerdict { kAccept, kReject, kJump };

  explicit InnovationMonitor(const InnovationMonitorConfig& config) noexcept : config_(config) {}

  void reset(double t_s) noexcept;

  /// The scale of the wheels' configured noise for the next prediction (>= 1).
  [[nodiscard]] double slip_scale() const noexcept { return slip_scale_; }

  /// One gyro-turn innovation (PoseFilter::turn_innovation(), before correcting) over dt_s,
  /// made with the wheels' noise scaled by slip_scale().
  void on_turn(const PoseFilter::Innovation& in, double dt_s, double t_s) noexcept;

  /// One yaw innovation: whether to correct with it, leave it out or take it as a jump.
  YawVerdict on_yaw(const PoseFilter::Innovation& in, double t_s) noexcept;

  /// A period without a valid IMU reading.
  void on_imu_missing(double t_s) noexcept;

  /// The filter's covariance after the period's corrections: the lost check.
  void on_covariance(const PoseFilter::Covariance& p, double t_s) noexcept;

  [[nodiscard]] const EstimateHealth& health() const noexcept { return health_; }

 private:
  void raise(EstimateLevel level, EstimateReason reason, double t_s) noexcept;
  void settle(double t_s) noexcept;

  InnovationMonitorConfig config_;
  EstimateHealth health_;
  double slip_scale_ = 1.0;
  double excess_mean_ = 0.0;     // mean of (innovation^2 - what the gyro and state explain)
  double wheel_var_mean_ = 0.0;  // mean of the wheels' configured turn variance
  int yaw_outliers_ = 0;
  double first_outlier_rad_ = 0.0;
  double imu_missing_since_s_ = -1.0;
  double wheels_wrong_since_s_ = -1.0;  // since when the slip ratio is above lost_slip_ratio
  double cause_seen_s_ = 0.0;           // the last time the degraded cause was seen
  bool jumped_ = false;
};

}  // namespace ddmr::estimation
