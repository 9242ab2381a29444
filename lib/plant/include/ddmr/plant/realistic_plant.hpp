#pragma once

// A robot with real actuators and sensors, seeded so that runs repeat:
// - each wheel is a first-order motor (time constant tau) with speed and acceleration
//   saturation, behind `command_latency_steps` periods of command latency;
// - optional slip: each wheel's ground speed is r w (1 + slip_std N(0,1)), so encoders
//   and ground truth disagree;
// - quadrature encoders with the robot's encoder_counts_per_rev counts;
// - a SEN0386-style IMU yaw with white noise and a slow drift (gyro bias integrated).
// The true geometry is the robot as built (RobotDescription::geometry, never the calibrated
// one) times wheel_radius_scale_* and wheel_separation_scale.
// The robot's facts (geometry, wheel limits, counts) come from kinematics::RobotDescription;
// these parameters are the plant's own imperfections.

#include <array>
#include <cstdint>
#include <random>

#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/kinematics/robot_description.hpp"
#include "ddmr/plant/plant.hpp"

namespace ddmr::plant {

struct RealisticPlantParams {
  double motor_time_constant_s = 0.05;
  int command_latency_steps = 1;        ///< 0..8 control periods
  double imu_yaw_noise_rad = 0.002;     ///< white noise std on yaw
  double imu_yaw_drift_rad_s = 0.0002;  ///< yaw drift from an uncorrected gyro bias
  double imu_yaw_rate_noise_rad_s = 0.01;
  double slip_std = 0.0;                 ///< relative ground-speed noise per wheel
  double wheel_radius_scale_left = 1.0;  ///< true radius / nominal radius
  double wheel_radius_scale_right = 1.0;
  double wheel_separation_scale = 1.0;  ///< true separation / nominal separation
  double integration_step_s = 0.0005;   ///< internal substep of the motor and pose
  /// A push: at push_at_s (< 0: never) the robot is shoved push_lateral_m sideways (to its
  /// left; negative: right) and turned by push_turn_rad. The wheels slide, so the encoders
  /// do not see it (the IMU sees the turn): only an outside position fix does.
  double push_at_s = -1.0;
  double push_lateral_m = 0.0;
  double push_turn_rad = 0.0;
  std::uint64_t seed = 1;
};

class RealisticPlant final : public Plant {
 public:
  static constexpr int kMaxLatencySteps = 8;

  /// Throws std::invalid_argument when a parameter is out of range.
  /// `robot` is the nominal robot (the true one differs by the scales).
  RealisticPlant(const kinematics::RobotDescription& robot, const RealisticPlantParams& params);
  void reset(const kinematics::Pose2& pose) override;
  void step(const kinematics::WheelSpeeds& command, double dt_s) noexcept override;
  [[nodiscard]] SensorReading read_sensors() const noexcept override { return reading_; }
  [[nodiscard]] kinematics::Pose2 true_pose() const noexcept override { return pose_; }
  [[nodiscard]] kinematics::WheelSpeeds wheel_speeds() const noexcept override { return wheels_; }
  [[nodiscard]] double time_s() const noexcept override { return t_s_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "realistic"; }

 private:
  void sample_sensors() noexcept;

  kinematics::DiffDriveGeometry geometry_;
  kinematics::RobotDescription robot_;
  RealisticPlantParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<kinematics::WheelSpeeds, kMaxLatencySteps + 1> pending_{};
  int pending_head_ = 0;
  kinematics::Pose2 pose_;
  kinematics::WheelSpeeds wheels_;
  double left_angle_rad_ = 0.0;
  double right_angle_rad_ = 0.0;
  double t_s_ = 0.0;
  bool pushed_ = false;
  double slip_left_ = 1.0;  // the last step's ground-speed factors, for the gyro
  double slip_right_ = 1.0;
  SensorReading reading_;
};

}  // namespace ddmr::plant
