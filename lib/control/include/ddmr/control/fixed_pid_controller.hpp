#pragma once

// The fixed-gain PID baseline: the variable PID (its limits and sign) with constant gains,
// K_P K_I K_D per channel (GainSchedule::fixed).

#include "ddmr/control/controller_descriptor.hpp"
#include "ddmr/control/gain_schedule.hpp"
#include "ddmr/control/variable_pid_controller.hpp"

namespace ddmr::control {

struct FixedPidConfig {
  /// The limits and sign (the keys shared with variable_pid); its gain schedules are
  /// replaced by the constant gains below.
  VariablePidConfig pid;
  PidGains x{12.0, 1550.0, 0.3};
  PidGains y{12.0, 1550.0, 0.3};
  PidGains theta{12.0, 1550.0, 0.3};

  /// The variable PID config this controller runs.
  [[nodiscard]] VariablePidConfig resolved() const noexcept {
    VariablePidConfig c = pid;
    c.x = GainSchedule::fixed(x);
    c.y = GainSchedule::fixed(y);
    c.theta = GainSchedule::fixed(theta);
    return c;
  }
};

/// "fixed_pid": controller.fixed_pid.{x,y,theta}.{kp, ki, kd} (tuned), with controller.sign
/// and the channel limits of variable_pid (pid_shared_parameters.hpp).
[[nodiscard]] ControllerDescriptor fixed_pid_descriptor();

}  // namespace ddmr::control
