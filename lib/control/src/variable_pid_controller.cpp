#include "ddmr/control/variable_pid_controller.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>

#include "ddmr/control/parameter_table.hpp"
#include "ddmr/control/pid_shared_parameters.hpp"

namespace ddmr::control {

VariablePidController::VariablePidController(const VariablePidConfig& config,
                                             std::string_view name) noexcept
    : config_(config),
      name_(name),
      x_(config.x_limits),
      y_(config.y_limits),
      theta_(config.theta_limits) {}

void VariablePidController::reset() noexcept {
  x_.reset();
  y_.reset();
  theta_.reset();
}

ControllerOutput VariablePidController::step(const ControllerInput& in) noexcept {
  ControllerOutput out;
  out.error = kinematics::tracking_error(in.desired, in.estimate);
  const double e = out.error.distance_m();
  const PidGains gx = config_.x.at(e);
  out.gains = gx;
  // Eq. 10: e_v from the x channel; e_theta from the y channel plus B, the theta channel.
  const double e_v = x_.step(out.error.x_m, gx, in.dt_s);
  const double e_theta =
      std::clamp(y_.step(out.error.y_m, config_.y.at(e), in.dt_s) +
                     theta_.step(out.error.theta_rad, config_.theta.at(e), in.dt_s),
                 -config_.omega_correction_limit_rad_s, config_.omega_correction_limit_rad_s);
  const double sign = config_.sign == SignConvention::kStable ? 1.0 : -1.0;
  out.command.v_m_s = in.desired_twist.v_m_s + sign * e_v;
  out.command.omega_rad_s = in.desired_twist.omega_rad_s + sign * e_theta;
  return out;
}

namespace {

const ParameterTable<VariablePidConfig>& parameter_table() {
  static const ParameterTable<VariablePidConfig> table = [] {
    ParameterTable<VariablePidConfig> t;
    const auto self = [](VariablePidConfig& c) -> VariablePidConfig& { return c; };
    add_sign_parameter(t, self);
    // Eq. 14's coefficients of each channel, with the bounds `ddmr tune` searches (the order
    // of the search: docs/tuning.md's tables).
    const std::pair<const char*, GainSchedule VariablePidConfig::*> channels[] = {
        {"x", &VariablePidConfig::x},
        {"y", &VariablePidConfig::y},
        {"theta", &VariablePidConfig::theta}};
    struct Coefficient {
      const char* key;
      double GainSchedule::*member;
      TuneRange tune;
    };
    const Coefficient coefficients[] = {
        {"a1", &GainSchedule::a1, {0.01, 200.0}},  {"a2", &GainSchedule::a2, {1e-3, 1e4}},
        {"b1", &GainSchedule::b1, {1e-3, 5000.0}}, {"b2", &GainSchedule::b2, {1e-4, 1e4}},
        {"c1", &GainSchedule::c1, {1e-4, 50.0}},   {"c2", &GainSchedule::c2, {1e-3, 1e3}}};
    for (const auto& [channel, schedule] : channels) {
      for (const Coefficient& k : coefficients) {
        t.number(
            std::string("variable_pid.") + channel + "." + k.key,
            [schedule, m = k.member](VariablePidConfig& c) -> double& { return (c.*schedule).*m; },
            kNonNegative, k.tune);
      }
    }
    add_limit_parameters(t, self);
    return t;
  }();
  return table;
}

}  // namespace

VariablePidConfig variable_pid_config(const ControllerConfig& config) {
  return parameter_table().build(config);
}

LinearisedLoops variable_pid_loops(const VariablePidConfig& c, double error_m) {
  return {c.x.at(error_m), c.y.at(error_m), c.theta.at(error_m),
          c.x_limits.derivative_filter_tau_s};
}

ControllerDescriptor variable_pid_descriptor() {
  return {"variable_pid", parameter_table().parameters(),
          [](const ControllerConfig& config) {
            return std::make_unique<VariablePidController>(variable_pid_config(config));
          },
          [](const ControllerConfig& config, double error_m, double) {
            return variable_pid_loops(variable_pid_config(config), error_m);
          }};
}

}  // namespace ddmr::control
