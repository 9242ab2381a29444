#pragma once

// The keys variable_pid and fixed_pid share, because fixed_pid is the variable PID with
// constant gains: controller.sign and the channel limits under controller.variable_pid.
// Both declare them through these, identically, so they have one value (and one default).

#include <string>
#include <utility>

#include "ddmr/control/parameter_table.hpp"
#include "ddmr/control/variable_pid_controller.hpp"

namespace ddmr::control {

/// controller.sign: "stable" or "paper_literal" (SignConvention). `pid` is callable as
/// VariablePidConfig&(Config&).
template <class Config, class Pid>
void add_sign_parameter(ParameterTable<Config>& table, Pid pid) {
  table.template choice<SignConvention>(
      "sign", [pid](Config& c) -> SignConvention& { return pid(c).sign; },
      {{"stable", SignConvention::kStable}, {"paper_literal", SignConvention::kPaperLiteral}});
}

/// controller.variable_pid.{x,y,theta}_limits.{output_limit, integral_limit,
/// anti_windup_time_s, derivative_filter_tau_s} and .omega_correction_limit_rad_s.
template <class Config, class Pid>
void add_limit_parameters(ParameterTable<Config>& table, Pid pid) {
  const std::pair<const char*, PidChannelLimits VariablePidConfig::*> channels[] = {
      {"x_limits", &VariablePidConfig::x_limits},
      {"y_limits", &VariablePidConfig::y_limits},
      {"theta_limits", &VariablePidConfig::theta_limits}};
  struct Field {
    const char* key;
    double PidChannelLimits::*member;
    ParameterRange range;
  };
  const Field fields[] = {
      {"output_limit", &PidChannelLimits::output_limit, kPositive},
      {"integral_limit", &PidChannelLimits::integral_limit, kNonNegative},
      {"anti_windup_time_s", &PidChannelLimits::anti_windup_time_s, kNonNegative},
      {"derivative_filter_tau_s", &PidChannelLimits::derivative_filter_tau_s, kNonNegative}};
  for (const auto& [channel, limits] : channels) {
    for (const Field& f : fields) {
      table.number(
          std::string("variable_pid.") + channel + "." + f.key,
          [pid, limits, m = f.member](Config& c) -> double& { return (pid(c).*limits).*m; },
          f.range);
    }
  }
  table.number(
      "variable_pid.omega_correction_limit_rad_s",
      [pid](Config& c) -> double& { return pid(c).omega_correction_limit_rad_s; }, kPositive);
}

}  // namespace ddmr::control
