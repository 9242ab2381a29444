#pragma once

// Shared by the profiles: the pose part of a reference sample at curve parameter u, with the
// heading unwrapped against the previous sample's so that the table's theta is continuous.

#include <cmath>
#include <numbers>

#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::trajectory {

/// What a sample needs of the curve at u, from one derivative evaluation where C' is
/// resolvable (NurbsCurve's own fall-backs where it vanishes).
struct CurvePose {
  CurveDerivatives d;
  double speed = 0.0;  ///< |C'(u)|
  double heading_rad = 0.0;
  double kappa_1_m = 0.0;
  double heading_rate = 0.0;  ///< d(heading)/du
};

inline CurvePose curve_pose(const NurbsCurve& curve, double u) {
  CurvePose p;
  p.d = curve.derivatives(u, 3);
  p.speed = p.d[1].norm();
  if (p.speed >= curve.vanishing_speed()) {
    const double cross = p.d[1].x() * p.d[2].y() - p.d[1].y() * p.d[2].x();
    p.heading_rad = std::atan2(p.d[1].y(), p.d[1].x());
    p.kappa_1_m = cross / (p.speed * p.speed * p.speed);
    p.heading_rate = cross / (p.speed * p.speed);
  } else {
    p.heading_rad = curve.heading(u);
    p.kappa_1_m = curve.curvature(u);
    p.heading_rate = curve.heading_rate(u);
  }
  return p;
}

/// `theta` unwrapped to within pi of `previous`.
inline double unwrap_near(double theta, double previous) {
  return previous + std::remainder(theta - previous, 2.0 * std::numbers::pi);
}

/// Sets x, y, theta (unwrapped after `previous` unless `first`), kappa and u of `s`, and
/// returns the pose it used.
inline CurvePose fill_curve_pose(const NurbsCurve& curve, double u, bool first,
                                 const ReferenceSample& previous, ReferenceSample& s) {
  const CurvePose p = curve_pose(curve, u);
  s.x_m = p.d[0].x();
  s.y_m = p.d[0].y();
  s.theta_rad = first ? p.heading_rad : unwrap_near(p.heading_rad, previous.theta_rad);
  s.kappa_1_m = p.kappa_1_m;
  s.u = u;
  return p;
}

}  // namespace ddmr::trajectory
