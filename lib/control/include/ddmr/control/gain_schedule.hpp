#pragma once

// Eq. 14: PID gains that vary with the tracking error e. Real-time safe.

#include <algorithm>

namespace ddmr::control {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
};

/// K_P = a1 + a2 e, K_I = b1 - b2 e, K_D = c1 + c2 e (note the minus on b2: the paper
/// lowers the integral gain as the error grows). Gains are floored at 0, which only
/// matters for K_I beyond e = b1 / b2.
struct GainSchedule {
  double a1 = 12.0;
  double a2 = 100.0;
  double b1 = 1550.0;
  double b2 = 0.1;
  double c1 = 0.3;
  double c2 = 144.0;

  [[nodiscard]] PidGains at(double error_m) const noexcept {
    return {std::max(0.0, a1 + a2 * error_m), std::max(0.0, b1 - b2 * error_m),
            std::max(0.0, c1 + c2 * error_m)};
  }
  /// Constant gains: the fixed-gain PID baseline (a2 = b2 = c2 = 0).
  [[nodiscard]] static GainSchedule fixed(const PidGains& g) noexcept {
    return {g.kp, 0.0, g.ki, 0.0, g.kd, 0.0};
  }
};

}  // namespace ddmr::control
