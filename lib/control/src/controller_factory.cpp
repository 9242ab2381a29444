#include "ddmr/control/controller_factory.hpp"

#include <stdexcept>

namespace ddmr::control {

std::unique_ptr<Controller> make_controller(const ControllerConfig& config) {
  if (const ControllerDescriptor* d = find_controller(config.kind)) {
    return d->make(config);
  }
  std::string known;
  for (const auto& k : controller_kinds()) {
    known += (known.empty() ? "" : ", ") + k;
  }
  throw std::invalid_argument("unknown controller '" + config.kind + "' (known: " + known + ")");
}

}  // namespace ddmr::control
