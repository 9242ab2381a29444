#include "ddmr/estimation/innovation_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace ddmr::estimation {

void InnovationMonitor::reset(double t_s) noexcept {
  health_ = {};
  health_.since_s = t_s;
  slip_scale_ = 1.0;
  excess_mean_ = wheel_var_mean_ = 0.0;
  yaw_outliers_ = 0;
  imu_missing_since_s_ = wheels_wrong_since_s_ = -1.0;
  cause_seen_s_ = t_s;
  jumped_ = false;
}

void InnovationMonitor::raise(EstimateLevel level, EstimateReason reason, double t_s) noexcept {
  cause_seen_s_ = t_s;
  if (health_.level == EstimateLevel::kLost || level < health_.level ||
      (level == health_.level && reason == health_.reason)) {
    return;
  }
  health_.level = level;
  health_.reason = reason;
  health_.since_s = t_s;
}

void InnovationMonitor::settle(double t_s) noexcept {
  // A heading jump stays (the push's lateral part is never measured); the rest recover.
  if (health_.level == EstimateLevel::kDegraded && !jumped_ &&
      t_s - cause_seen_s_ >= config_.recover_s) {
    health_.level = EstimateLevel::kOk;
    health_.reason = EstimateReason::kNone;
    health_.since_s = t_s;
  }
}

void InnovationMonitor::on_turn(const PoseFilter::Innovation& in, double dt_s,
                                double t_s) noexcept {
  const double alpha = std::clamp(dt_s / config_.window_s, 0.0, 1.0);
  // The wheels' part of the variance as configured (without this period's scale).
  const double wheel_var = in.wheel_variance / (slip_scale_ * slip_scale_);
  const double explained = in.variance - in.wheel_variance;
  // One reading counts at most 5 sigma of the variance it was judged with: a glitch moves the
  // mean by a little, a sensor that stays off by a lot moves it all the way.
  constexpr double kClipNis = 25.0;
  const double square = std::min(in.value * in.value, kClipNis * in.variance);
  excess_mean_ += alpha * (square - explained - excess_mean_);
  wheel_var_mean_ += alpha * (wheel_var - wheel_var_mean_);
  constexpr double kMaxRatio = 1e4;  // the wheels at most 100 times noisier than configured
  const double ratio = wheel_var_mean_ > 0.0 ? excess_mean_ / wheel_var_mean_ : 1.0;
  slip_scale_ = std::sqrt(std::clamp(ratio, 1.0, kMaxRatio));
  health_.slip_ratio = slip_scale_;
  if (slip_scale_ > config_.slip_degraded_ratio) {
    raise(EstimateLevel::kDegraded, EstimateReason::kWheelsDisagreeWithGyro, t_s);
  }
  if (slip_scale_ <= config_.lost_slip_ratio) {
    wheels_wrong_since_s_ = -1.0;
  } else if (wheels_wrong_since_s_ < 0.0) {
    wheels_wrong_since_s_ = t_s;
  } else if (t_s - wheels_wrong_since_s_ >= config_.lost_after_s) {
    raise(EstimateLevel::kLost, EstimateReason::kWheelsDisagreeWithGyro, t_s);
  }
  settle(t_s);
}

InnovationMonitor::YawVerdict InnovationMonitor::on_yaw(const PoseFilter::Innovation& in,
                                                        double t_s) noexcept {
  imu_missing_since_s_ = -1.0;
  if (in.nis <= config_.yaw_gate_nis) {
    yaw_outliers_ = 0;
    return YawVerdict::kAccept;
  }
  // Outliers in a row that agree (within the gate's width of the first) are a jump.
  const double width = 2.0 * std::sqrt(config_.yaw_gate_nis * in.variance);
  if (yaw_outliers_ == 0 || std::abs(in.value - first_outlier_rad_) > width) {
    yaw_outliers_ = 0;
    first_outlier_rad_ = in.value;
  }
  if (++yaw_outliers_ < config_.jump_readings) {
    return YawVerdict::kReject;
  }
  yaw_outliers_ = 0;
  jumped_ = true;
  health_.heading_jump_rad = in.value;
  raise(EstimateLevel::kDegraded, EstimateReason::kHeadingJumped, t_s);
  return YawVerdict::kJump;
}

void InnovationMonitor::on_imu_missing(double t_s) noexcept {
  if (imu_missing_since_s_ < 0.0) {
    imu_missing_since_s_ = t_s;
  }
  if (t_s - imu_missing_since_s_ >= config_.imu_missing_s) {
    raise(EstimateLevel::kDegraded, EstimateReason::kImuMissing, t_s);
  }
}

void InnovationMonitor::on_covariance(const PoseFilter::Covariance& p, double t_s) noexcept {
  const Eigen::Matrix2d xy = p.topLeftCorner<2, 2>();
  // The larger eigenvalue of a symmetric 2x2, in closed form.
  const double mean = 0.5 * (xy(0, 0) + xy(1, 1));
  const double half_diff = 0.5 * (xy(0, 0) - xy(1, 1));
  const double major_var = mean + std::sqrt(half_diff * half_diff + xy(0, 1) * xy(0, 1));
  if (3.0 * std::sqrt(std::max(major_var, 0.0)) > config_.lost_position_m) {
    raise(EstimateLevel::kLost, EstimateReason::kPositionUncertain, t_s);
  }
  settle(t_s);
}

}  // namespace ddmr::estimation
