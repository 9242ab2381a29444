#include "ddmr/estimation/odometry_estimator.hpp"

#include <numbers>

#include "ddmr/kinematics/angle.hpp"
#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::estimation {

void OdometryEstimator::reset(const kinematics::Pose2& pose, const EstimatorInput& first) noexcept {
  state_ = {};
  state_.pose = pose;
  last_ = first;
  imu_offset_rad_ = kinematics::wrap_angle(pose.theta_rad - first.imu_yaw_rad);
  filter_.reset(pose);
  dead_reckoning_.reset();
  monitor_.reset(first.t_s);
  report_covariance();
}

double OdometryEstimator::count_m(double radius_m) const noexcept {
  return 2.0 * std::numbers::pi * radius_m / counts_per_rev_;
}

void OdometryEstimator::report_covariance() noexcept {
  state_.pose_covariance = config_.kind == EstimatorConfig::Kind::kFilter
                               ? to_pose_covariance(filter_.covariance().topLeftCorner<3, 3>())
                               : dead_reckoning_.covariance(state_.pose.theta_rad);
}

void OdometryEstimator::correct_filter(const EstimatorInput& in, double dt_s) noexcept {
  // The gyro's turn over the increment, its rate's mean at the two ends; not across a gap in
  // the readings (an outage), whose turn the rates at its ends do not tell.
  constexpr double kMaxGyroGap_s = 0.05;
  if (in.imu_valid && last_.imu_valid && dt_s > 0.0 && dt_s <= kMaxGyroGap_s) {
    const double gyro_turn = 0.5 * (in.imu_yaw_rate_rad_s + last_.imu_yaw_rate_rad_s) * dt_s;
    monitor_.on_turn(filter_.turn_innovation(gyro_turn), dt_s, in.t_s);
    (void)filter_.correct_turn(gyro_turn);
  }
  if (!in.imu_valid) {
    monitor_.on_imu_missing(in.t_s);
  } else {
    const double yaw = kinematics::wrap_angle(in.imu_yaw_rad + imu_offset_rad_);
    const PoseFilter::Innovation seen = filter_.yaw_innovation(yaw);
    switch (monitor_.on_yaw(seen, in.t_s)) {
      case InnovationMonitor::YawVerdict::kJump:
        filter_.widen_heading(seen.value, config_.health.push_lateral_std_m);
        (void)filter_.correct_yaw(yaw);
        break;
      case InnovationMonitor::YawVerdict::kAccept:
        (void)filter_.correct_yaw(yaw);
        break;
      case InnovationMonitor::YawVerdict::kReject:
        break;
    }
  }
  monitor_.on_covariance(filter_.covariance(), in.t_s);
  state_.health = monitor_.health();
}

void OdometryEstimator::update_filter(const EstimatorInput& in, double d_left_rad,
                                      double d_right_rad) noexcept {
  const double dt = in.t_s - last_.t_s;
  filter_.predict(d_left_rad, d_right_rad, dt > 0.0 ? dt : 0.0, monitor_.slip_scale());
  // Only a new reading corrects: a control period without a fresh frame hands the last one
  // again, and applying its yaw twice would count one measurement as two (a covariance that
  // shrinks on nothing) or let one outlier repeat into an agreeing "jump".
  if (dt > 0.0) {
    correct_filter(in, dt);
  }
  state_.pose = filter_.pose();
  report_covariance();
  if (dt > 0.0) {
    // The twist of the corrected wheel distances.
    const double e = filter_.state()(PoseFilter::kAsymmetry);
    kinematics::DiffDriveGeometry corrected = geometry_;
    corrected.wheel_radius_left_m = geometry_.left_radius_m() * (1.0 + e);
    corrected.wheel_radius_right_m = geometry_.right_radius_m() * (1.0 - e);
    const kinematics::Twist moved =
        kinematics::forward_kinematics(corrected, {d_left_rad, d_right_rad});
    state_.wheel_speeds = {d_left_rad / dt, d_right_rad / dt};
    state_.twist = {moved.v_m_s / dt, moved.omega_rad_s / dt};
  }
  last_ = in;
}

EstimatedState OdometryEstimator::extrapolated(double age_s) const noexcept {
  EstimatedState out = state_;
  const double dt = age_s > kMaxExtrapolation_s ? kMaxExtrapolation_s : age_s;
  if (dt > 0.0) {
    out.pose_covariance = carried(out.pose_covariance, out.twist.v_m_s * dt,
                                  out.pose.theta_rad + 0.5 * out.twist.omega_rad_s * dt);
    out.pose = kinematics::integrate_arc(out.pose, out.twist, dt);
  }
  return out;
}

const EstimatedState& OdometryEstimator::update(const EstimatorInput& in) noexcept {
  const double rad_per_count = 2.0 * std::numbers::pi / counts_per_rev_;
  const double d_left = static_cast<double>(in.left_counts - last_.left_counts) * rad_per_count;
  const double d_right = static_cast<double>(in.right_counts - last_.right_counts) * rad_per_count;
  if (config_.kind == EstimatorConfig::Kind::kFilter) {
    update_filter(in, d_left, d_right);
    return state_;
  }
  // Eq. 1 on the wheel angles turned (each wheel its own radius): the same products as
  // 0.5 r (dL + dR) and r (dR - dL) / 2l when the radii are equal.
  const kinematics::Twist moved = kinematics::forward_kinematics(geometry_, {d_left, d_right});
  const double distance = moved.v_m_s;
  const double turn = moved.omega_rad_s;
  dead_reckoning_.predict(geometry_.left_radius_m() * d_left, geometry_.right_radius_m() * d_right,
                          state_.pose.theta_rad);
  state_.pose = kinematics::integrate_displacement(state_.pose, distance, turn);

  const double dt = in.t_s - last_.t_s;
  if (dt > 0.0) {
    state_.wheel_speeds = {d_left / dt, d_right / dt};
    state_.twist = {distance / dt, turn / dt};
    const double tau = config_.yaw_fusion_time_constant_s;
    if (in.imu_valid && tau >= 0.0) {
      const double gain = dt / (tau + dt);
      const double imu_yaw = kinematics::wrap_angle(in.imu_yaw_rad + imu_offset_rad_);
      state_.pose.theta_rad = kinematics::wrap_angle(
          state_.pose.theta_rad + gain * kinematics::wrap_angle(imu_yaw - state_.pose.theta_rad));
      const double imu_noise_rad = config_.filter.imu_yaw_noise_rad;
      dead_reckoning_.blend_heading(gain, imu_noise_rad * imu_noise_rad);
    }
  }
  report_covariance();
  last_ = in;
  return state_;
}

}  // namespace ddmr::estimation
