#pragma once

// A simulated robot: it takes wheel-speed commands and reports what the real robot's
// sensors would (cumulative encoder counts, IMU yaw), plus the ground truth for logging.

#include <cstdint>
#include <string_view>

#include "ddmr/kinematics/pose.hpp"

namespace ddmr::plant {

/// What the Arduino would report.
struct SensorReading {
  double t_s = 0.0;
  std::int64_t left_counts = 0;   ///< cumulative encoder counts, left wheel
  std::int64_t right_counts = 0;  ///< cumulative encoder counts, right wheel
  double imu_yaw_rad = 0.0;       ///< wrapped to (-pi, pi]
  double imu_yaw_rate_rad_s = 0.0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Place the robot at rest at `pose`, time 0. Not real-time safe (may reseed).
  virtual void reset(const kinematics::Pose2& pose) = 0;
  /// Advance by dt_s with this wheel-speed command. Real-time safe.
  virtual void step(const kinematics::WheelSpeeds& command, double dt_s) noexcept = 0;
  [[nodiscard]] virtual SensorReading read_sensors() const noexcept = 0;
  /// Ground truth, for logging and metrics only; a controller must not see it.
  [[nodiscard]] virtual kinematics::Pose2 true_pose() const noexcept = 0;
  /// The wheels' actual angular speeds.
  [[nodiscard]] virtual kinematics::WheelSpeeds wheel_speeds() const noexcept = 0;
  [[nodiscard]] virtual double time_s() const noexcept = 0;
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

}  // namespace ddmr::plant
