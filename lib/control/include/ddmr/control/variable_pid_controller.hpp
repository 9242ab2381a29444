#pragma once

// The paper's variable-parameter PID (eq. 10 and 14) on the robot-frame error (eq. 4).

#include "ddmr/control/controller.hpp"
#include "ddmr/control/controller_descriptor.hpp"
#include "ddmr/control/gain_schedule.hpp"
#include "ddmr/control/linearised_loops.hpp"
#include "ddmr/control/pid_channel.hpp"

namespace ddmr::control {

/// How the PID outputs e_v and e_theta enter the command.
/// kStable: v = v_d + e_v, omega = omega_d + e_theta (the form Kanayama's law has; see
///   docs/control.md). kPaperLiteral: the paper's u = [V_d - V_G, theta-dot_d - theta-dot]
///   read literally, v = v_d - e_v, omega = omega_d - e_theta, which diverges.
enum class SignConvention { kStable, kPaperLiteral };

struct VariablePidConfig {
  GainSchedule x;
  GainSchedule y;
  GainSchedule theta;
  PidChannelLimits x_limits{0.5, 0.5, 0.05, 0.01};      ///< e_v in m/s
  PidChannelLimits y_limits{3.0, 3.0, 0.05, 0.01};      ///< part of e_theta, rad/s
  PidChannelLimits theta_limits{3.0, 3.0, 0.05, 0.01};  ///< part of e_theta, rad/s
  double omega_correction_limit_rad_s = 3.0;            ///< |e_theta| after the sum
  SignConvention sign = SignConvention::kStable;
};

class VariablePidController final : public Controller {
 public:
  explicit VariablePidController(const VariablePidConfig& config,
                                 std::string_view name = "variable_pid") noexcept;
  void reset() noexcept override;
  [[nodiscard]] ControllerOutput step(const ControllerInput& in) noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }

 private:
  VariablePidConfig config_;
  std::string_view name_;
  PidChannel x_;
  PidChannel y_;
  PidChannel theta_;
};

/// "variable_pid": controller.sign, controller.variable_pid.{x,y,theta}.{a1..c2} (tuned),
/// the channel limits and omega_correction_limit_rad_s (pid_shared_parameters.hpp).
[[nodiscard]] ControllerDescriptor variable_pid_descriptor();

/// The typed config from the generic values (start-up only: allocates).
[[nodiscard]] VariablePidConfig variable_pid_config(const ControllerConfig& config);

/// Linearised (eq. 10 about a straight reference): e_v from the x channel, e_theta from the
/// y and theta channels, at the gains the schedule gives at `error_m`.
[[nodiscard]] LinearisedLoops variable_pid_loops(const VariablePidConfig& config, double error_m);

}  // namespace ddmr::control
