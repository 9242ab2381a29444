#pragma once

// Builds a controller by name at start-up (allocates; not real-time safe).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ddmr/control/controller.hpp"
#include "ddmr/control/kanayama_controller.hpp"
#include "ddmr/control/variable_pid_controller.hpp"

namespace ddmr::control {

struct ControllerConfig {
  std::string kind = "variable_pid";  ///< one of controller_kinds()
  VariablePidConfig variable_pid;
  /// fixed_pid uses the limits and sign of variable_pid with these constant gains.
  PidGains fixed_x{12.0, 1550.0, 0.3};
  PidGains fixed_y{12.0, 1550.0, 0.3};
  PidGains fixed_theta{12.0, 1550.0, 0.3};
  KanayamaConfig kanayama;
  /// Applied by the tracking step (not the controller): see loop::TrackingStepConfig.
  double feedforward_lead_s = 0.0;
};

/// "variable_pid", "fixed_pid", "kanayama", "feedforward".
[[nodiscard]] const std::vector<std::string>& controller_kinds();

/// Throws std::invalid_argument naming the known kinds when `kind` is not one of them.
[[nodiscard]] std::unique_ptr<Controller> make_controller(const ControllerConfig& config);

}  // namespace ddmr::control
