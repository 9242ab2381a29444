#include "ddmr/control/kanayama_controller.hpp"

#include <cmath>
#include <memory>

#include "ddmr/control/parameter_table.hpp"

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

ControllerDescriptor kanayama_descriptor() {
  static const ParameterTable<KanayamaConfig> table = [] {
    ParameterTable<KanayamaConfig> t;
    t.number("kanayama.kx_1_s", [](KanayamaConfig& c) -> double& { return c.kx_1_s; }, kNonNegative,
             {0.1, 100.0});
    t.number("kanayama.ky_1_m2", [](KanayamaConfig& c) -> double& { return c.ky_1_m2; },
             kNonNegative, {0.1, 1e4});
    t.number("kanayama.ktheta_1_m", [](KanayamaConfig& c) -> double& { return c.ktheta_1_m; },
             kNonNegative, {0.1, 500.0});
    return t;
  }();
  return {"kanayama", table.parameters(),
          [](const ControllerConfig& config) {
            return std::make_unique<KanayamaController>(table.build(config));
          },
          // v = v_r cos e_theta + K_x e_x, omega = omega_r + v_r (K_y e_y + K_theta sin e_theta):
          // proportional channels, the lateral ones scaled by v_r.
          [](const ControllerConfig& config, double, double v_r_m_s) {
            const KanayamaConfig k = table.build(config);
            return LinearisedLoops{{k.kx_1_s, 0.0, 0.0},
                                   {v_r_m_s * k.ky_1_m2, 0.0, 0.0},
                                   {v_r_m_s * k.ktheta_1_m, 0.0, 0.0},
                                   0.0};
          }};
}

}  // namespace ddmr::control
