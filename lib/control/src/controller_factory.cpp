#include "ddmr/control/controller_factory.hpp"

#include <stdexcept>

#include "ddmr/control/feedforward_controller.hpp"

namespace ddmr::control {

const std::vector<std::string>& controller_kinds() {
  static const std::vector<std::string> kinds{"variable_pid", "fixed_pid", "kanayama",
                                              "feedforward"};
  return kinds;
}

std::unique_ptr<Controller> make_controller(const ControllerConfig& config) {
  if (config.kind == "variable_pid") {
    return std::make_unique<VariablePidController>(config.variable_pid);
  }
  if (config.kind == "fixed_pid") {
    VariablePidConfig fixed = config.variable_pid;
    fixed.x = GainSchedule::fixed(config.fixed_x);
    fixed.y = GainSchedule::fixed(config.fixed_y);
    fixed.theta = GainSchedule::fixed(config.fixed_theta);
    return std::make_unique<VariablePidController>(fixed, "fixed_pid");
  }
  if (config.kind == "kanayama") {
    return std::make_unique<KanayamaController>(config.kanayama);
  }
  if (config.kind == "feedforward") {
    return std::make_unique<FeedforwardController>();
  }
  std::string known;
  for (const auto& k : controller_kinds()) {
    known += (known.empty() ? "" : ", ") + k;
  }
  throw std::invalid_argument("unknown controller '" + config.kind + "' (known: " + known + ")");
}

}  // namespace ddmr::control
