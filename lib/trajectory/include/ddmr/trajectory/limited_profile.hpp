#pragma once

// A time-optimal-style speed profile over arc length that respects the robot's limits.

#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::trajectory {

struct SpeedLimits {
  double v_max_m_s = 0.3;
  double a_max_m_s2 = 0.5;       ///< tangential acceleration and braking
  double a_lat_max_m_s2 = 1.0;   ///< v^2 |kappa|
  double omega_max_rad_s = 2.0;  ///< v |kappa|
  double wheel_speed_max_rad_s = 10.0;
  double wheel_radius_m = 0.0475;
  double half_track_m = 0.15;  ///< l: half the wheel separation
  double ds_m = 0.001;         ///< arc-length grid of the forward and backward passes
};

/// Starts and ends at rest. At every arc-length grid point, v is capped by v_max,
/// sqrt(a_lat/|kappa|), omega_max/|kappa| and the wheel limit r w_max / (1 + |kappa| l):
/// the faster wheel turns at (v/r)(1 + |kappa| l), and where |kappa| > 1/l the inner wheel
/// turns backwards. A forward pass then limits acceleration and a backward pass braking.
/// Throws CurveError when a limit is not positive and finite.
[[nodiscard]] ReferenceTable make_limited_profile(const NurbsCurve& curve,
                                                  const SpeedLimits& limits, double period_s);

}  // namespace ddmr::trajectory
