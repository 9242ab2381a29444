#pragma once

// The list of controllers: the built-in ones of controller_registry.cpp (one line each) and
// any a test registers. The loader, the tuner, `--controller` and the factory all read it.
// Start-up only (allocates; not for the control thread).

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ddmr/control/controller_descriptor.hpp"

namespace ddmr::control {

/// Every registered controller, the built-in ones first, in their order (the order of
/// controller_kinds() and of the loader's error messages).
[[nodiscard]] std::span<const ControllerDescriptor> controllers();

/// Null when no controller has that name.
[[nodiscard]] const ControllerDescriptor* find_controller(std::string_view name);

/// The declaration of a parameter key (ControllerParameter::key) by any registered
/// controller; null when none declares it.
[[nodiscard]] const ControllerParameter* find_parameter(std::string_view key);

/// The names, in registry order: "variable_pid", "fixed_pid", "kanayama", "feedforward".
[[nodiscard]] const std::vector<std::string>& controller_kinds();

/// The hook for a controller that is not built in (tests/control/controller_registry_test.cpp
/// adds one to show that a descriptor is all a controller needs). Call it before loading a
/// scenario that names it, never while another thread reads the registry; it invalidates the span
/// of controllers() and the pointers find_controller() and find_parameter() gave. Throws
/// std::invalid_argument for a name already registered, a key another controller declares
/// differently, or a tunable key outside controller.<name>.
void register_controller(ControllerDescriptor descriptor);

}  // namespace ddmr::control
