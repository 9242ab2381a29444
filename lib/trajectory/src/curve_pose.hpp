#pragma once

// Shared by the profiles: the pose part of a reference sample at curve parameter u, with the
// heading unwrapped against the previous sample's so that the table's theta is continuous.

#include <cmath>
#include <numbers>

#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::trajectory {

/// Sets x, y, theta (unwrapped after `previous` unless `first`), kappa and u of `s`, and
/// returns C(u) and C'(u).
inline CurveDerivatives fill_curve_pose(const NurbsCurve& curve, double u, bool first,
                                        const ReferenceSample& previous, ReferenceSample& s) {
  const CurveDerivatives d = curve.derivatives(u, 1);
  s.x_m = d[0].x();
  s.y_m = d[0].y();
  const double theta = curve.heading(u);
  s.theta_rad = first ? theta
                      : previous.theta_rad +
                            std::remainder(theta - previous.theta_rad, 2.0 * std::numbers::pi);
  s.kappa_1_m = curve.curvature(u);
  s.u = u;
  return d;
}

}  // namespace ddmr::trajectory
