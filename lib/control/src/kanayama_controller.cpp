#include "ddmr/control/kanayama_controller.hpp"

#include <cmath>

namespace ddmr::control {

ControllerOutput KanayamaController::step(const ControllerInput& in) noexcept {
  ControllerOutput out;
  out.error = kinematics::tracking_error(in.desired, in.estimate);
  const double vr = in.desired_twist.v_m_s;
  out.command.v_m_s = vr * std::cos(out.error.theta_rad) + config_.kx_1_s * out.error.x_m;
  out.command.omega_rad_s =
      in.desired_twist.omega_rad_s +
      vr * (config_.ky_1_m2 * out.error.y_m + config_.ktheta_1_m * std::sin(out.error.theta_rad));
  return out;
}

}  // namespace ddmr::control
