#include "ddmr/estimation/pose_filter.hpp"

#include <cmath>
#include <numbers>

#include "ddmr/kinematics/angle.hpp"
#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::estimation {

PoseFilter::PoseFilter(const kinematics::DiffDriveGeometry& geometry,
                       const PoseFilterConfig& config, double wheel_asymmetry_prior) noexcept
    : geometry_(geometry), config_(config), asymmetry_prior_(wheel_asymmetry_prior) {
  if (config.encoder_counts_per_rev > 0.0) {
    // One count's turn on each wheel, each increment off by a triangular error of 1/6 count^2.
    const double count_rad = 2.0 * std::numbers::pi / config.encoder_counts_per_rev;
    const double two_l = 2.0 * geometry.half_track_m();
    const double left = geometry.left_radius_m() * count_rad / two_l;
    const double right = geometry.right_radius_m() * count_rad / two_l;
    quantisation_var_ = (left * left + right * right) / 6.0;
  }
  reset({});
}

void PoseFilter::reset(const kinematics::Pose2& pose) noexcept {
  x_.setZero();
  x_(kX) = pose.x_m;
  x_(kY) = pose.y_m;
  x_(kTheta) = pose.theta_rad;
  p_.setZero();
  // The IMU's frame was aligned on one reading, whose noise is now an offset of its own.
  p_(kYawError, kYawError) = config_.imu_yaw_noise_rad * config_.imu_yaw_noise_rad;
  p_(kYawDrift, kYawDrift) = config_.yaw_drift_prior_rad_s * config_.yaw_drift_prior_rad_s;
  p_(kAsymmetry, kAsymmetry) = asymmetry_prior_ * asymmetry_prior_;
  last_dt_s_ = 0.0;
}

kinematics::Pose2 PoseFilter::pose() const noexcept {
  return {x_(kX), x_(kY), x_(kTheta)};
}

void PoseFilter::predict(double left_rad, double right_rad, double dt_s,
                         double slip_scale) noexcept {
  const double e = x_(kAsymmetry);
  const double two_l = 2.0 * geometry_.half_track_m();
  const double left_nominal_m = geometry_.left_radius_m() * left_rad;
  const double right_nominal_m = geometry_.right_radius_m() * right_rad;
  const double left_m = left_nominal_m * (1.0 + e);
  const double right_m = right_nominal_m * (1.0 - e);
  const double distance = 0.5 * (left_m + right_m);
  const double turn = (right_m - left_m) / two_l;
  const double mid = x_(kTheta) + 0.5 * turn;
  const double c = std::cos(mid);
  const double s = std::sin(mid);

  // The Jacobians at the midpoint heading: of the state, and of the state on the two wheel
  // distances (their noise).
  Covariance f = Covariance::Identity();
  f(kX, kTheta) = -distance * s;
  f(kY, kTheta) = distance * c;
  const double d_distance_de = 0.5 * (left_nominal_m - right_nominal_m);
  const double d_turn_de = -(left_nominal_m + right_nominal_m) / two_l;
  f(kX, kAsymmetry) = d_distance_de * c - 0.5 * distance * s * d_turn_de;
  f(kY, kAsymmetry) = d_distance_de * s + 0.5 * distance * c * d_turn_de;
  f(kTheta, kAsymmetry) = d_turn_de;
  f(kYawError, kYawDrift) = dt_s;
  Eigen::Matrix<double, kStates, 2> g = Eigen::Matrix<double, kStates, 2>::Zero();
  const double lever = distance / (2.0 * two_l);
  g(kX, 0) = 0.5 * c + lever * s;
  g(kX, 1) = 0.5 * c - lever * s;
  g(kY, 0) = 0.5 * s - lever * c;
  g(kY, 1) = 0.5 * s + lever * c;
  g(kTheta, 0) = -1.0 / two_l;
  g(kTheta, 1) = 1.0 / two_l;
  const double slip = config_.wheel_slip_fraction * slip_scale;
  const Eigen::Vector2d wheel_var(slip * slip * left_m * left_m, slip * slip * right_m * right_m);

  const kinematics::Pose2 moved =
      kinematics::integrate_displacement({x_(kX), x_(kY), x_(kTheta)}, distance, turn);
  x_(kX) = moved.x_m;
  x_(kY) = moved.y_m;
  x_(kTheta) = kinematics::wrap_angle(moved.theta_rad);
  x_(kYawError) += x_(kYawDrift) * dt_s;

  p_ = f * p_ * f.transpose();
  p_ += g * wheel_var.asDiagonal() * g.transpose();
  const double drift_walk = config_.yaw_drift_walk_rad_s_per_sqrt_s;
  p_(kYawDrift, kYawDrift) += drift_walk * drift_walk * (dt_s > 0.0 ? dt_s : 0.0);
  const double asymmetry_walk = config_.wheel_asymmetry_walk_per_sqrt_m;
  p_(kAsymmetry, kAsymmetry) += asymmetry_walk * asymmetry_walk * std::abs(distance);

  // For correct_turn(): the gyro sees turn + bias dt + the increment's own turn noise.
  last_turn_rad_ = turn;
  last_dt_s_ = dt_s;
  last_turn_h_.setZero();
  last_turn_h_(kYawDrift) = dt_s;
  last_turn_h_(kAsymmetry) = d_turn_de;
  const Eigen::Vector2d turn_row(-1.0 / two_l, 1.0 / two_l);
  last_turn_noise_cov_ = g * wheel_var.cwiseProduct(turn_row);
  last_turn_noise_var_ = turn_row.dot(wheel_var.cwiseProduct(turn_row));
}

PoseFilter::Innovation PoseFilter::turn_innovation(double gyro_turn_rad) const noexcept {
  Innovation out;
  const double r = config_.gyro_rate_noise_rad_s * last_dt_s_;
  out.value = gyro_turn_rad - last_turn_rad_ - x_(kYawDrift) * last_dt_s_;
  out.variance =
      last_turn_h_.dot(p_ * last_turn_h_) + last_turn_noise_var_ + r * r + quantisation_var_;
  out.nis = out.variance > 0.0 ? out.value * out.value / out.variance : 0.0;
  out.wheel_variance = last_turn_noise_var_;
  return out;
}

PoseFilter::Innovation PoseFilter::correct_turn(double gyro_turn_rad) noexcept {
  if (!(last_dt_s_ > 0.0)) {
    return {};
  }
  const Innovation in = turn_innovation(gyro_turn_rad);
  // The state's covariance with the measurement: through the bias and the asymmetry
  // (P H^T), and through this increment's wheel noise, which moved the pose too.
  const Vector cross = p_ * last_turn_h_ + last_turn_noise_cov_;
  const Vector gain = cross / in.variance;
  x_ += gain * in.value;
  x_(kTheta) = kinematics::wrap_angle(x_(kTheta));
  p_ -= gain * in.variance * gain.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  last_dt_s_ = 0.0;  // one correction per increment
  return in;
}

PoseFilter::Innovation PoseFilter::yaw_innovation(double imu_yaw_rad) const noexcept {
  // z = theta + yaw error: H = e_theta + e_yaw_error.
  Innovation out;
  out.value = kinematics::wrap_angle(imu_yaw_rad - x_(kTheta) - x_(kYawError));
  const double r = config_.imu_yaw_noise_rad * config_.imu_yaw_noise_rad;
  out.variance = p_(kTheta, kTheta) + 2.0 * p_(kTheta, kYawError) + p_(kYawError, kYawError) + r;
  out.nis = out.value * out.value / out.variance;
  return out;
}

PoseFilter::Innovation PoseFilter::correct_yaw(double imu_yaw_rad) noexcept {
  const Innovation in = yaw_innovation(imu_yaw_rad);
  const Vector ph = p_.col(kTheta) + p_.col(kYawError);
  const double r = config_.imu_yaw_noise_rad * config_.imu_yaw_noise_rad;
  const Vector gain = ph / in.variance;
  x_ += gain * in.value;
  x_(kTheta) = kinematics::wrap_angle(x_(kTheta));
  // Joseph form, (I - K H) P (I - K H)^T + K R K^T: stays symmetric and positive.
  Covariance a = Covariance::Identity();
  a.col(kTheta) -= gain;
  a.col(kYawError) -= gain;
  p_ = a * p_ * a.transpose() + r * gain * gain.transpose();
  return in;
}

void PoseFilter::widen_heading(double jump_rad, double lateral_std_m) noexcept {
  p_(kTheta, kTheta) += jump_rad * jump_rad;
  p_(kX, kX) += lateral_std_m * lateral_std_m;
  p_(kY, kY) += lateral_std_m * lateral_std_m;
}

}  // namespace ddmr::estimation
