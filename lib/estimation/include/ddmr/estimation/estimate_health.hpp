#pragma once

// How far the estimate can be trusted, beside the link's health: ok, degraded (a sensor
// disagrees beyond its noise and the filter leans on the other one) or lost (the filter's
// own uncertainty is past what a run may steer from: the run stops, Fault::kEstimateLost).
// Set by InnovationMonitor (innovation_monitor.hpp) from the filter's innovations.

#include <cstdint>

namespace ddmr::estimation {

enum class EstimateLevel : std::uint8_t { kOk = 0, kDegraded = 1, kLost = 2 };

enum class EstimateReason : std::uint8_t {
  kNone = 0,
  /// The gyro's turn is not the wheels' beyond their noise: slip, a wheel off the floor, a
  /// wrong radius. The wheels' noise is raised to what the innovations show (the gyro leads).
  kWheelsDisagreeWithGyro = 1,
  /// The IMU yaw jumped and the wheels did not: the robot was pushed (or lifted and turned).
  /// The heading follows the IMU; the lateral part of such a push is unobservable.
  kHeadingJumped = 2,
  /// No valid IMU reading: odometry alone, the heading uncorrected.
  kImuMissing = 3,
  /// The filter's 3-sigma position ellipse is wider than the configured bound.
  kPositionUncertain = 4,
};

struct EstimateHealth {
  EstimateLevel level = EstimateLevel::kOk;
  EstimateReason reason = EstimateReason::kNone;
  double since_s = 0.0;           ///< the reading time (EstimatorInput::t_s) the level began
  double heading_jump_rad = 0.0;  ///< the last heading jump taken from the IMU (kHeadingJumped)
  double slip_ratio = 1.0;        ///< the wheels' noise seen, over the configured (>= 1)
};

[[nodiscard]] constexpr const char* level_name(EstimateLevel level) noexcept {
  switch (level) {
    case EstimateLevel::kOk:
      return "ok";
    case EstimateLevel::kDegraded:
      return "degraded";
    case EstimateLevel::kLost:
      return "lost";
  }
  return "?";
}

/// One phrase for a summary line or an event.
[[nodiscard]] constexpr const char* reason_text(EstimateReason reason) noexcept {
  switch (reason) {
    case EstimateReason::kNone:
      return "the sensors agree";
    case EstimateReason::kWheelsDisagreeWithGyro:
      return "the wheels and the gyro disagree (slip, a wheel off the floor or a wrong radius): "
             "leaning on the gyro";
    case EstimateReason::kHeadingJumped:
      return "the IMU yaw jumped and the wheels did not (a push): heading taken from the IMU, "
             "the lateral part unobservable";
    case EstimateReason::kImuMissing:
      return "no valid IMU reading: odometry alone";
    case EstimateReason::kPositionUncertain:
      return "the position's 3-sigma ellipse is wider than estimator.health.lost_position_m";
  }
  return "?";
}

}  // namespace ddmr::estimation
