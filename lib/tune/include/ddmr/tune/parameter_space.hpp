#pragma once

// The coefficients `ddmr tune` searches for a controller: its tunable parameters, in its
// descriptor's order and within their bounds (lib/control: for the variable PID a_i, b_i,
// c_i of each channel (18), for the fixed-gain PID kp, ki, kd of each channel (9), for
// Kanayama K_x, K_y, K_theta (3)). All are positive and span decades, so the search runs on
// their logarithms.

#include <string>
#include <vector>

#include "ddmr/control/controller_config.hpp"

namespace ddmr::tune {

struct Parameter {
  std::string name;  ///< the config key under controller.<kind>, e.g. "x.a1"
  std::string key;   ///< the same below controller (ControllerParameter::key), "variable_pid.x.a1"
  double lower = 0.0;
  double upper = 0.0;
  double start = 0.0;
};

class ParameterSpace {
 public:
  /// Throws std::invalid_argument for a controller with nothing to tune (feedforward) or
  /// none of that name.
  ParameterSpace(const std::string& controller_kind, const control::ControllerConfig& start);

  [[nodiscard]] const std::vector<Parameter>& parameters() const noexcept { return params_; }
  [[nodiscard]] std::size_t size() const noexcept { return params_.size(); }

  /// Search coordinates (log10 of each value) of the starting point, and the bounds.
  [[nodiscard]] std::vector<double> start_point() const;
  [[nodiscard]] std::vector<double> lower_bounds() const;
  [[nodiscard]] std::vector<double> upper_bounds() const;

  /// The controller config at search coordinates `x`.
  [[nodiscard]] control::ControllerConfig apply(const std::vector<double>& x) const;
  /// The values (not logarithms) at `x`, in parameters() order.
  [[nodiscard]] std::vector<double> values(const std::vector<double>& x) const;

 private:
  control::ControllerConfig base_;
  std::vector<Parameter> params_;
};

}  // namespace ddmr::tune
