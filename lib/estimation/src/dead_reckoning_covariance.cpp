#include "ddmr/estimation/dead_reckoning_covariance.hpp"

#include <cmath>

namespace ddmr::estimation {

namespace {

// d(x, y, theta) / d(d_L, d_R) of one arc, at the midpoint heading.
Eigen::Matrix<double, 3, 2> wheel_jacobian(double mid_heading_rad, double half_track_m) noexcept {
  const double c = std::cos(mid_heading_rad);
  const double s = std::sin(mid_heading_rad);
  Eigen::Matrix<double, 3, 2> g;
  g << 0.5 * c, 0.5 * c, 0.5 * s, 0.5 * s, -1.0 / (2.0 * half_track_m), 1.0 / (2.0 * half_track_m);
  return g;
}

// d(x, y, theta)+ / d(x, y, theta): the heading's error moves the position sideways.
Eigen::Matrix3d motion_jacobian(double distance_m, double mid_heading_rad) noexcept {
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 2) = -distance_m * std::sin(mid_heading_rad);
  f(1, 2) = distance_m * std::cos(mid_heading_rad);
  return f;
}

}  // namespace

DeadReckoningCovariance::DeadReckoningCovariance(double wheel_slip_fraction, double count_left_m,
                                                 double count_right_m, double half_track_m) noexcept
    : slip_fraction_(wheel_slip_fraction),
      count_left_m_(count_left_m),
      count_right_m_(count_right_m),
      half_track_m_(half_track_m) {}

void DeadReckoningCovariance::predict(double left_m, double right_m,
                                      double heading_before_rad) noexcept {
  const double distance = 0.5 * (left_m + right_m);
  const double mid = heading_before_rad + 0.5 * (right_m - left_m) / (2.0 * half_track_m_);
  const Eigen::Matrix3d f = motion_jacobian(distance, mid);
  const Eigen::Matrix<double, 3, 2> g = wheel_jacobian(mid, half_track_m_);
  const double sl = slip_fraction_ * std::abs(left_m);
  const double sr = slip_fraction_ * std::abs(right_m);
  p_ = f * p_ * f.transpose() + g * Eigen::Vector2d(sl * sl, sr * sr).asDiagonal() * g.transpose();
}

void DeadReckoningCovariance::blend_heading(double gain, double reading_variance_rad2) noexcept {
  // theta+ = (1 - g) theta + g z: the row and column of theta scale by (1 - g), and the
  // reading's noise enters with g^2.
  const double keep = 1.0 - gain;
  p_.row(2) *= keep;
  p_.col(2) *= keep;
  p_(2, 2) += gain * gain * reading_variance_rad2;
}

PoseCovariance DeadReckoningCovariance::covariance(double heading_rad) const noexcept {
  const Eigen::Matrix<double, 3, 2> g = wheel_jacobian(heading_rad, half_track_m_);
  const Eigen::Vector2d quantisation(count_left_m_ * count_left_m_ / 12.0,
                                     count_right_m_ * count_right_m_ / 12.0);
  return to_pose_covariance(p_ + g * quantisation.asDiagonal() * g.transpose());
}

PoseCovariance to_pose_covariance(const Eigen::Matrix3d& p) noexcept {
  // The mean of the two triangles: exactly symmetric whatever the rounding.
  return {p(0, 0),
          0.5 * (p(0, 1) + p(1, 0)),
          p(1, 1),
          0.5 * (p(0, 2) + p(2, 0)),
          0.5 * (p(1, 2) + p(2, 1)),
          p(2, 2)};
}

Eigen::Matrix3d to_matrix(const PoseCovariance& c) noexcept {
  Eigen::Matrix3d p;
  p << c.xx_m2, c.xy_m2, c.x_theta_m_rad, c.xy_m2, c.yy_m2, c.y_theta_m_rad, c.x_theta_m_rad,
      c.y_theta_m_rad, c.theta_theta_rad2;
  return p;
}

PoseCovariance carried(const PoseCovariance& c, double distance_m,
                       double mid_heading_rad) noexcept {
  const Eigen::Matrix3d f = motion_jacobian(distance_m, mid_heading_rad);
  return to_pose_covariance(f * to_matrix(c) * f.transpose());
}

}  // namespace ddmr::estimation
