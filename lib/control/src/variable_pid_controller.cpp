#include "ddmr/control/variable_pid_controller.hpp"

#include <algorithm>

namespace ddmr::control {

VariablePidController::VariablePidController(const VariablePidConfig& config,
                                             std::string_view name) noexcept
    : config_(config),
      name_(name),
      x_(config.x_limits),
      y_(config.y_limits),
      theta_(config.theta_limits) {}

void VariablePidController::reset() noexcept {
  x_.reset();
  y_.reset();
  theta_.reset();
}

ControllerOutput VariablePidController::step(const ControllerInput& in) noexcept {
  ControllerOutput out;
  out.error = kinematics::tracking_error(in.desired, in.estimate);
  const double e = out.error.distance_m();
  const PidGains gx = config_.x.at(e);
  out.gains = gx;
  // Eq. 10: e_v from the x channel; e_theta from the y channel plus B, the theta channel.
  const double e_v = x_.step(out.error.x_m, gx, in.dt_s);
  const double e_theta =
      std::clamp(y_.step(out.error.y_m, config_.y.at(e), in.dt_s) +
                     theta_.step(out.error.theta_rad, config_.theta.at(e), in.dt_s),
                 -config_.omega_correction_limit_rad_s, config_.omega_correction_limit_rad_s);
  const double sign = config_.sign == SignConvention::kStable ? 1.0 : -1.0;
  out.command.v_m_s = in.desired_twist.v_m_s + sign * e_v;
  out.command.omega_rad_s = in.desired_twist.omega_rad_s + sign * e_theta;
  return out;
}

}  // namespace ddmr::control
