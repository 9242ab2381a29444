#include "ddmr/plant/ideal_plant.hpp"

#include <cmath>
#include <numbers>

#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::plant {

void IdealPlant::reset(const kinematics::Pose2& pose) {
  pose_ = pose;
  wheels_ = {};
  left_angle_rad_ = right_angle_rad_ = 0.0;
  t_s_ = 0.0;
}

void IdealPlant::step(const kinematics::WheelSpeeds& command, double dt_s) noexcept {
  wheels_ = command;
  pose_ =
      kinematics::integrate_arc(pose_, kinematics::forward_kinematics(geometry_, command), dt_s);
  left_angle_rad_ += command.left_rad_s * dt_s;
  right_angle_rad_ += command.right_rad_s * dt_s;
  t_s_ += dt_s;
}

SensorReading IdealPlant::read_sensors() const noexcept {
  const double scale = counts_per_rev_ / (2.0 * std::numbers::pi);
  SensorReading r;
  r.t_s = t_s_;
  r.left_counts = std::llround(left_angle_rad_ * scale);
  r.right_counts = std::llround(right_angle_rad_ * scale);
  r.imu_yaw_rad = pose_.theta_rad;
  r.imu_yaw_rate_rad_s = kinematics::forward_kinematics(geometry_, wheels_).omega_rad_s;
  return r;
}

}  // namespace ddmr::plant
