#pragma once

// The exact unicycle: wheels follow commands instantly, the pose integrates exactly
// (arc integration), sensors are exact (encoder counts are rounded to the nearest count).

#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/kinematics/robot_description.hpp"
#include "ddmr/plant/plant.hpp"

namespace ddmr::plant {

class IdealPlant final : public Plant {
 public:
  explicit IdealPlant(const kinematics::RobotDescription& robot) noexcept
      : geometry_(robot.geometry), counts_per_rev_(robot.encoder_counts_per_rev) {}
  void reset(const kinematics::Pose2& pose) override;
  void step(const kinematics::WheelSpeeds& command, double dt_s) noexcept override;
  [[nodiscard]] SensorReading read_sensors() const noexcept override;
  [[nodiscard]] kinematics::Pose2 true_pose() const noexcept override { return pose_; }
  [[nodiscard]] kinematics::WheelSpeeds wheel_speeds() const noexcept override { return wheels_; }
  [[nodiscard]] double time_s() const noexcept override { return t_s_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "ideal"; }

 private:
  kinematics::DiffDriveGeometry geometry_;
  double counts_per_rev_;
  kinematics::Pose2 pose_;
  kinematics::WheelSpeeds wheels_;
  double left_angle_rad_ = 0.0;
  double right_angle_rad_ = 0.0;
  double t_s_ = 0.0;
};

}  // namespace ddmr::plant
