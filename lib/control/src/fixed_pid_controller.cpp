#include "ddmr/control/fixed_pid_controller.hpp"

#include <memory>
#include <string>
#include <utility>

#include "ddmr/control/parameter_table.hpp"
#include "ddmr/control/pid_shared_parameters.hpp"

namespace ddmr::control {

ControllerDescriptor fixed_pid_descriptor() {
  static const ParameterTable<FixedPidConfig> table = [] {
    ParameterTable<FixedPidConfig> t;
    const auto pid = [](FixedPidConfig& c) -> VariablePidConfig& { return c.pid; };
    add_sign_parameter(t, pid);
    add_limit_parameters(t, pid);
    // The gains of each channel, with the bounds `ddmr tune` searches (in this order).
    const std::pair<const char*, PidGains FixedPidConfig::*> channels[] = {
        {"x", &FixedPidConfig::x}, {"y", &FixedPidConfig::y}, {"theta", &FixedPidConfig::theta}};
    struct Gain {
      const char* key;
      double PidGains::*member;
      TuneRange tune;
    };
    const Gain gains[] = {{"kp", &PidGains::kp, {0.01, 200.0}},
                          {"ki", &PidGains::ki, {1e-3, 5000.0}},
                          {"kd", &PidGains::kd, {1e-4, 50.0}}};
    for (const auto& [channel, member] : channels) {
      for (const Gain& g : gains) {
        t.number(
            std::string("fixed_pid.") + channel + "." + g.key,
            [member, m = g.member](FixedPidConfig& c) -> double& { return (c.*member).*m; },
            kNonNegative, g.tune);
      }
    }
    return t;
  }();
  return {"fixed_pid", table.parameters(),
          [](const ControllerConfig& config) {
            return std::make_unique<VariablePidController>(table.build(config).resolved(),
                                                           "fixed_pid");
          },
          [](const ControllerConfig& config, double error_m, double) {
            return variable_pid_loops(table.build(config).resolved(), error_m);
          }};
}

}  // namespace ddmr::control
