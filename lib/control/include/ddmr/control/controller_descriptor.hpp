#pragma once

// Everything the rest of ddmr knows about one controller: its name (controller.kind), its
// parameters (the YAML keys the loader reads and the coefficients `ddmr tune` searches, as
// data) and how to build it. Each controller's file defines its own; controller_registry.cpp
// lists them. docs/architecture.md, "Where to add: a controller".

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ddmr/control/controller.hpp"
#include "ddmr/control/controller_config.hpp"
#include "ddmr/control/controller_parameter.hpp"
#include "ddmr/control/linearised_loops.hpp"

namespace ddmr::control {

struct ControllerDescriptor {
  std::string name;
  /// In YAML reading order. Tunable ones (below controller.<name>) in `ddmr tune`'s search
  /// order. A key two controllers share (controller.sign for both PIDs) is declared by both,
  /// identically, and has one value.
  std::vector<ControllerParameter> parameters;
  /// Builds the controller from the values in the config (start-up: allocates).
  std::function<std::unique_ptr<Controller>(const ControllerConfig&)> make;
  /// The controller linearised at tracking error e (m) and reference speed v_r (m/s), for
  /// the stability bound (stability_bound.hpp); empty when it has no such linearisation
  /// (feedforward has no feedback), and then no bound is checked.
  std::function<LinearisedLoops(const ControllerConfig&, double, double)> linearise;
};

}  // namespace ddmr::control
