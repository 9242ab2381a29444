#pragma once

// The linearised loops of a PID-type tracking controller, and how much delay they take
// before they go unstable: the documented stability bound that `ddmr tune`'s results are
// checked against (docs/tuning.md, "Stability bounds"). Linearised about a straight
// reference at speed v_r > 0, the error model (eq. 3-9) splits into
//   longitudinal: e_x' = -e_v,                 e_v = C_x(s) e_x
//   lateral:      e_y' = v_r e_theta, e_theta' = -e_omega, e_omega = C_y(s) e_y + C_theta(s)
//   e_theta
// with each channel C(s) = kp + ki / s + kd s / (tau_d s + 1) (lib/control's PidChannel) and
// the command reaching the robot through the motor lag 1 / (tau s + 1) and a delay. The loops
// broken at the command are L_x = C_x M / s and L_lat = M (C_theta + v_r C_y / s) / s.
// Offline analysis (start-up or tests): not for the control loop.

#include "ddmr/control/gain_schedule.hpp"

namespace ddmr::control {

struct LoopPlant {
  double motor_time_constant_s = 0.05;
  double derivative_filter_tau_s = 0.01;  ///< tau_d of the channels' derivative filter
};

struct LoopMargins {
  bool stable_without_delay = false;  ///< every closed-loop pole in the left half-plane
  double crossover_rad_s = 0.0;       ///< the gain crossover that sets the delay margin
  double phase_margin_rad = 0.0;      ///< at that crossover, in (0, 2 pi]
  /// The largest pure delay the loop takes and stays stable (0 when unstable without
  /// delay; +inf when |L| never reaches 1).
  double delay_margin_s = 0.0;
};

[[nodiscard]] LoopMargins longitudinal_margins(const PidGains& x, const LoopPlant& plant);

/// v_r > 0: at v_r = 0 the lateral error is not controllable through the heading.
[[nodiscard]] LoopMargins lateral_margins(const PidGains& y, const PidGains& theta, double v_r_m_s,
                                          const LoopPlant& plant);

}  // namespace ddmr::control
