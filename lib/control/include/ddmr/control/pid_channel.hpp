#pragma once

// One PID channel with the parts a real loop needs: back-calculation anti-windup plus an
// integral clamp, a first-order filter on the derivative, output saturation, a bumpless
// start, and dt from the measured period. Real-time safe; includes only <cmath>-level code.

#include "ddmr/control/gain_schedule.hpp"

namespace ddmr::control {

struct PidChannelLimits {
  double output_limit = 1e9;             ///< |u| <= this
  double integral_limit = 1e9;           ///< |integral term| <= this (same units as u)
  double anti_windup_time_s = 0.05;      ///< back-calculation time constant T_t
  double derivative_filter_tau_s = 0.0;  ///< first-order low-pass on de/dt; 0 = none
};

class PidChannel {
 public:
  explicit PidChannel(const PidChannelLimits& limits = {}) noexcept : limits_(limits) {}

  /// Forget the state. The next step starts bumplessly: no derivative kick and an empty
  /// integrator. Real-time safe.
  void reset() noexcept;

  /// u = kp e + I + kd de/dt, saturated. I integrates ki e and is bled back by
  /// (u_sat - u) / T_t when the output saturates (so the integral term, not the
  /// integral of e, is the state: a change of K_I does not step the output).
  /// dt_s <= 0 (a repeated timestamp) holds the previous output. Real-time safe.
  [[nodiscard]] double step(double error, const PidGains& gains, double dt_s) noexcept;

  [[nodiscard]] double integral_term() const noexcept { return integral_; }
  [[nodiscard]] double derivative() const noexcept { return derivative_; }
  [[nodiscard]] bool saturated() const noexcept { return saturated_; }

 private:
  PidChannelLimits limits_;
  double integral_ = 0.0;
  double derivative_ = 0.0;
  double previous_error_ = 0.0;
  double previous_output_ = 0.0;
  bool started_ = false;
  bool saturated_ = false;
};

}  // namespace ddmr::control
