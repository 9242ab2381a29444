#include "ddmr/plant/realistic_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::plant {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("realistic plant: " + what);
  }
}

/// Advances one wheel by h: first-order approach to `target` with time constant tau,
/// its change capped at max_step. Returns the angle turned: exact for the exponential
/// (target h - (target - w0) tau alpha, with alpha = 1 - e^(-h/tau)),
/// trapezoidal when the acceleration cap binds.
double advance_wheel(double& speed, double target, double alpha, double tau, double h,
                     double max_step) noexcept {
  const double before = speed;
  const double change = alpha * (target - before);
  if (std::abs(change) <= max_step) {
    speed = before + change;
    return target * h - (target - before) * (tau > 0.0 ? tau * alpha : 0.0);
  }
  speed = before + std::copysign(max_step, change);
  return 0.5 * (before + speed) * h;
}

}  // namespace

RealisticPlant::RealisticPlant(const kinematics::RobotDescription& robot,
                               const RealisticPlantParams& params)
    : geometry_(robot.geometry), robot_(robot), params_(params), rng_(params.seed) {
  require(params.motor_time_constant_s >= 0.0, "motor_time_constant_s must be >= 0");
  require(robot.wheel_speed_max_rad_s > 0.0, "wheel_speed_max_rad_s must be > 0");
  require(robot.wheel_accel_max_rad_s2 > 0.0, "wheel_accel_max_rad_s2 must be > 0");
  require(params.command_latency_steps >= 0 && params.command_latency_steps <= kMaxLatencySteps,
          "command_latency_steps must be in 0..8");
  require(robot.encoder_counts_per_rev > 0.0, "encoder_counts_per_rev must be > 0");
  require(params.imu_yaw_noise_rad >= 0.0 && params.imu_yaw_rate_noise_rad_s >= 0.0 &&
              params.slip_std >= 0.0,
          "noise levels must be >= 0");
  require(params.wheel_radius_scale_left > 0.0 && params.wheel_radius_scale_right > 0.0 &&
              params.wheel_separation_scale > 0.0,
          "wheel radius and separation scales must be > 0");
  require(params.integration_step_s > 0.0, "integration_step_s must be > 0");
  reset({});
}

void RealisticPlant::reset(const kinematics::Pose2& pose) {
  rng_.seed(params_.seed);
  normal_.reset();
  pending_.fill({});
  pending_head_ = 0;
  pose_ = pose;
  wheels_ = {};
  left_angle_rad_ = right_angle_rad_ = 0.0;
  t_s_ = 0.0;
  pushed_ = false;
  slip_left_ = slip_right_ = 1.0;
  sample_sensors();
}

void RealisticPlant::step(const kinematics::WheelSpeeds& command, double dt_s) noexcept {
  if (!(dt_s > 0.0)) {
    return;
  }
  // Command latency: a ring of the last N+1 commands; the oldest is applied.
  const int slots = params_.command_latency_steps + 1;
  pending_[pending_head_] = command;
  pending_head_ = (pending_head_ + 1) % slots;
  kinematics::WheelSpeeds applied = pending_[pending_head_ % slots];
  if (params_.command_latency_steps == 0) {
    applied = command;
  }
  const double w_max = robot_.wheel_speed_max_rad_s;
  applied.left_rad_s = std::clamp(applied.left_rad_s, -w_max, w_max);
  applied.right_rad_s = std::clamp(applied.right_rad_s, -w_max, w_max);

  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / params_.integration_step_s)));
  const double h = dt_s / substeps;
  const double tau = params_.motor_time_constant_s;
  const double alpha = tau > 0.0 ? 1.0 - std::exp(-h / tau) : 1.0;
  const double max_step = robot_.wheel_accel_max_rad_s2 * h;
  const double slip_left = 1.0 + params_.slip_std * normal_(rng_);
  const double slip_right = 1.0 + params_.slip_std * normal_(rng_);
  slip_left_ = slip_left;
  slip_right_ = slip_right;
  for (int i = 0; i < substeps; ++i) {
    const double d_left =
        advance_wheel(wheels_.left_rad_s, applied.left_rad_s, alpha, tau, h, max_step);
    const double d_right =
        advance_wheel(wheels_.right_rad_s, applied.right_rad_s, alpha, tau, h, max_step);
    left_angle_rad_ += d_left;
    right_angle_rad_ += d_right;
    const double ground_left =
        d_left * geometry_.left_radius_m() * params_.wheel_radius_scale_left * slip_left;
    const double ground_right =
        d_right * geometry_.right_radius_m() * params_.wheel_radius_scale_right * slip_right;
    pose_ = kinematics::integrate_displacement(
        pose_, 0.5 * (ground_left + ground_right),
        (ground_right - ground_left) /
            (geometry_.wheel_separation_m * params_.wheel_separation_scale));
  }
  t_s_ += dt_s;
  if (!pushed_ && params_.push_at_s >= 0.0 && t_s_ >= params_.push_at_s) {
    pushed_ = true;
    pose_.x_m -= params_.push_lateral_m * std::sin(pose_.theta_rad);
    pose_.y_m += params_.push_lateral_m * std::cos(pose_.theta_rad);
    pose_.theta_rad = kinematics::wrap_angle(pose_.theta_rad + params_.push_turn_rad);
  }
  sample_sensors();
}

void RealisticPlant::sample_sensors() noexcept {
  const double scale = robot_.encoder_counts_per_rev / (2.0 * std::numbers::pi);
  reading_.t_s = t_s_;
  reading_.left_counts = static_cast<std::int64_t>(std::floor(left_angle_rad_ * scale));
  reading_.right_counts = static_cast<std::int64_t>(std::floor(right_angle_rad_ * scale));
  reading_.imu_yaw_rad =
      kinematics::wrap_angle(pose_.theta_rad + params_.imu_yaw_drift_rad_s * t_s_ +
                             params_.imu_yaw_noise_rad * normal_(rng_));
  // The gyro measures the body's turn: the wheels' ground speeds, their slip included.
  const double yaw_rate = (wheels_.right_rad_s * geometry_.right_radius_m() *
                               params_.wheel_radius_scale_right * slip_right_ -
                           wheels_.left_rad_s * geometry_.left_radius_m() *
                               params_.wheel_radius_scale_left * slip_left_) /
                          (geometry_.wheel_separation_m * params_.wheel_separation_scale);
  reading_.imu_yaw_rate_rad_s =
      yaw_rate + params_.imu_yaw_drift_rad_s + params_.imu_yaw_rate_noise_rad_s * normal_(rng_);
}

}  // namespace ddmr::plant
