#include "ddmr/control/feedforward_controller.hpp"

#include <memory>

namespace ddmr::control {

ControllerDescriptor feedforward_descriptor() {
  return {"feedforward",
          {},
          [](const ControllerConfig&) -> std::unique_ptr<Controller> {
            return std::make_unique<FeedforwardController>();
          },
          {}};  // no feedback: nothing to linearise
}

}  // namespace ddmr::control
