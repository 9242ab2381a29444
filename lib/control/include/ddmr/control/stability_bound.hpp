#pragma once

// The stability bound every tuned controller must keep (docs/tuning.md, "Stability
// bounds"): linearised about every straight reference the robot drives (0.05 m/s up to
// v_max) and, for a gain schedule, at every error up to kMaxScheduleError_m, both loops
// (stability_margin.hpp) are stable without delay and take at least kRequiredDelay_s of pure
// delay, on top of the motor lag, before they go unstable. kRequiredDelay_s is twice the worst
// uncompensated delay `ddmr tune`'s robust set holds: one period at 50 Hz plus the
// zero-order hold's half period (30 ms), rounded up to 50 ms. Offline (tuning, tests).

#include <string>

#include "ddmr/control/controller_config.hpp"
#include "ddmr/control/controller_descriptor.hpp"

namespace ddmr::control {

struct StabilityCheck {
  bool known = false;           ///< the controller has a linearisation (else nothing was checked)
  bool stable = false;          ///< every loop checked is stable without delay
  double delay_margin_s = 0.0;  ///< the smallest over the loops and points checked
  std::string where;            ///< the loop and point of the smallest
  [[nodiscard]] bool within_bound() const noexcept;
};

inline constexpr double kRequiredDelay_s = 0.05;
inline constexpr double kMaxScheduleError_m = 0.3;
inline constexpr double kSlowestReference_m_s = 0.05;

/// Throws std::invalid_argument for an unknown controller kind.
[[nodiscard]] StabilityCheck check_stability(const ControllerConfig& config, double v_max_m_s,
                                             double motor_time_constant_s);

}  // namespace ddmr::control
