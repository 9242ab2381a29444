#pragma once

// The open-loop baseline: command the desired twist and ignore the error.

#include "ddmr/control/controller.hpp"
#include "ddmr/control/controller_descriptor.hpp"

namespace ddmr::control {

class FeedforwardController final : public Controller {
 public:
  void reset() noexcept override {}
  [[nodiscard]] ControllerOutput step(const ControllerInput& in) noexcept override {
    ControllerOutput out;
    out.error = kinematics::tracking_error(in.desired, in.estimate);
    out.command = in.desired_twist;
    return out;
  }
  [[nodiscard]] std::string_view name() const noexcept override { return "feedforward"; }
};

/// "feedforward": no parameters (and so no YAML section and nothing to tune).
[[nodiscard]] ControllerDescriptor feedforward_descriptor();

}  // namespace ddmr::control
