#pragma once

// A controller linearised about a straight reference: the PID-type channel gains of the
// longitudinal loop (e_v from e_x) and of the lateral one (e_omega from e_y and e_theta) at a
// tracking error e (a gain schedule's argument) and reference speed v_r. What
// stability_margin.hpp analyses; each controller's descriptor says how it linearises.

#include "ddmr/control/gain_schedule.hpp"

namespace ddmr::control {

struct LinearisedLoops {
  PidGains x;  ///< e_v = C_x(s) e_x
  PidGains y;  ///< e_omega = C_y(s) e_y + C_theta(s) e_theta
  PidGains theta;
  double derivative_filter_tau_s = 0.0;
};

}  // namespace ddmr::control
