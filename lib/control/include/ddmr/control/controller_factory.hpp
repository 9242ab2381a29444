#pragma once

// Builds the controller a config names, through the registry (allocates; not real-time
// safe).

#include <memory>

#include "ddmr/control/controller.hpp"
#include "ddmr/control/controller_config.hpp"
#include "ddmr/control/controller_registry.hpp"

namespace ddmr::control {

/// Throws std::invalid_argument naming the known kinds when config.kind is not one of them.
[[nodiscard]] std::unique_ptr<Controller> make_controller(const ControllerConfig& config);

}  // namespace ddmr::control
