#pragma once

// A time-optimal-style speed profile over arc length that respects the robot's limits at
// every instant of the sampled reference, not only at grid points.

#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::trajectory {

struct SpeedLimits {
  double v_max_m_s = 0.3;
  double a_max_m_s2 = 0.5;       ///< tangential acceleration and braking
  double a_lat_max_m_s2 = 1.0;   ///< v^2 |kappa|
  double omega_max_rad_s = 2.0;  ///< v |kappa|, and the yaw rate of a turn in place
  double wheel_speed_max_rad_s = 10.0;
  double wheel_radius_m = 0.0475;
  double half_track_m = 0.15;  ///< l: half the wheel separation
  double ds_m = 0.001;         ///< arc-length grid of the forward and backward passes
};

/// Distance kept from a point where C' vanishes (a cusp or repeated control point, where
/// kappa is unbounded): the motion stops this far short of it and resumes this far past
/// it, and the turn in place holds the point itself. The reference's position jumps by at
/// most this much there.
inline constexpr double kStallClearanceM = 1e-7;

/// Starts and ends at rest, and stops at every tangent break (find_tangent_breaks) to turn
/// in place. Between stops, on an arc-length grid (every ds, every knot, refined where an
/// interval turns by more than 0.02 rad), |kappa| is bounded over each whole interval
/// (CurveBounds), and v is capped at the interval's nodes by v_max, sqrt(a_lat/K),
/// omega_max/K and the wheel limit r w_max / (1 + K l) (the faster wheel turns at
/// (v/r)(1 + |kappa| l); where |kappa| > 1/l the inner wheel turns backwards). A forward
/// pass then limits acceleration and a backward pass braking; with constant acceleration
/// between nodes v never exceeds the larger node speed, so the caps hold everywhere.
/// a_lat is planned with a margin of a_max omega_max period / 2, which covers the product
/// v |omega| of ReferenceTable::sample()'s interpolation between samples.
/// A turn in place keeps x, y fixed and v = 0, and ramps the yaw rate at
/// alpha = a_max / l (the wheels' rims accelerate at a_max) up to
/// min(omega_max, r w_max / l) (both wheels within their limit).
/// Throws CurveError when a limit is not positive and finite.
[[nodiscard]] ReferenceTable make_limited_profile(const NurbsCurve& curve,
                                                  const SpeedLimits& limits, double period_s);

}  // namespace ddmr::trajectory
