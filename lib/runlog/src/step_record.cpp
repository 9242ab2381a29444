#include "ddmr/runlog/step_record.hpp"

#include <cmath>
#include <cstdio>

#include "ddmr/kinematics/angle.hpp"

namespace ddmr::runlog {

StepRecord make_record(double t_s, const loop::TrackingResult& r, const kinematics::Pose2& truth,
                       const kinematics::WheelSpeeds& wheel_measured,
                       const trajectory::ReferenceSample* reference_at_truth) noexcept {
  StepRecord rec;
  rec.t_s = t_s;
  rec.reference = r.reference;
  rec.estimate = r.estimate.pose;
  rec.estimate_covariance = r.estimate.pose_covariance;
  rec.truth = truth;
  rec.error = r.control.error;
  const trajectory::ReferenceSample& then =
      reference_at_truth != nullptr ? *reference_at_truth : r.reference;
  rec.position_error_m = std::hypot(then.x_m - truth.x_m, then.y_m - truth.y_m);
  rec.heading_error_rad = kinematics::wrap_angle(then.theta_rad - truth.theta_rad);
  rec.gains = r.control.gains;
  rec.command = r.control.command;
  rec.wheel_command = r.wheel_command;
  rec.wheel_measured = wheel_measured;
  rec.estimate_health = r.estimate.health;
  return rec;
}

std::string_view csv_header() noexcept {
  return "t,x_ref,y_ref,theta_ref,v_ref,omega_ref,kappa_ref,s_ref,"
         "x,y,theta,x_true,y_true,theta_true,"
         "e_x,e_y,e_theta,e,e_theta_true,kp,ki,kd,v,omega,"
         "wheel_left_cmd,wheel_right_cmd,wheel_left,wheel_right,"
         "cov_xx,cov_xy,cov_yy,cov_xt,cov_yt,cov_tt";
}

void write_csv_row(std::ostream& out, const StepRecord& r) {
  char buf[1024];
  const int n = std::snprintf(
      buf, sizeof buf,
      "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
      "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
      "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
      r.t_s, r.reference.x_m, r.reference.y_m, r.reference.theta_rad, r.reference.v_m_s,
      r.reference.omega_rad_s, r.reference.kappa_1_m, r.reference.s_m, r.estimate.x_m,
      r.estimate.y_m, r.estimate.theta_rad, r.truth.x_m, r.truth.y_m, r.truth.theta_rad,
      r.error.x_m, r.error.y_m, r.error.theta_rad, r.position_error_m, r.heading_error_rad,
      r.gains.kp, r.gains.ki, r.gains.kd, r.command.v_m_s, r.command.omega_rad_s,
      r.wheel_command.left_rad_s, r.wheel_command.right_rad_s, r.wheel_measured.left_rad_s,
      r.wheel_measured.right_rad_s, r.estimate_covariance.xx_m2, r.estimate_covariance.xy_m2,
      r.estimate_covariance.yy_m2, r.estimate_covariance.x_theta_m_rad,
      r.estimate_covariance.y_theta_m_rad, r.estimate_covariance.theta_theta_rad2);
  out.write(buf, n);
}

}  // namespace ddmr::runlog
