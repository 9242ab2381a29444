#pragma once

// Closest-point projection onto a NurbsCurve, for the contour error.

#include <Eigen/Core>

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

struct Projection {
  double u = 0.0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double distance_m = 0.0;
};

/// The point of C on [u_lo, u_hi] closest to p: the best of `samples` evenly spaced
/// candidates (and `u_hint`, when it is in the window), refined by Newton on
/// C'(u).(C(u) - p) = 0 (The NURBS Book eq. 6.3) and kept in the window. Never farther
/// than the best candidate. Real-time safe (no allocation).
[[nodiscard]] Projection closest_point(const NurbsCurve& curve, const Eigen::Vector2d& p,
                                       double u_lo, double u_hi, int samples = 32,
                                       double u_hint = -1.0) noexcept;

/// Over the whole domain, with enough samples per knot span to find the global minimum on
/// curves whose spans turn by less than a half circle.
[[nodiscard]] Projection closest_point(const NurbsCurve& curve, const Eigen::Vector2d& p) noexcept;

}  // namespace ddmr::trajectory
