#pragma once

// A NurbsCurve cut at its knots into rational Bezier segments (The NURBS Book A5.1, knot
// insertion until every knot in the domain has multiplicity p). Within a span every
// quantity of the curve is a ratio of polynomials, which is what the certified bounds
// (CurveBounds) and the tangent-break search work on. Start-up only: allocates.

#include <vector>

#include "ddmr/trajectory/bernstein_polynomial.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

/// The non-empty knot span [u0, u1] as C(u) = (wx(t), wy(t)) / w(t), t = (u - u0)/(u1 - u0).
struct CurveSpan {
  double u0 = 0.0;
  double u1 = 0.0;
  BernsteinPolynomial wx;
  BernsteinPolynomial wy;
  BernsteinPolynomial w;  ///< > 0 on the span (positive weights)
  /// (nx, ny) = w (wx, wy)' - w' (wx, wy), derivatives in t: dC/dt = (nx, ny) / w^2. It has
  /// the tangent's direction and vanishes exactly where C' does, from this span's side.
  BernsteinPolynomial nx;
  BernsteinPolynomial ny;

  [[nodiscard]] double t_of(double u) const noexcept { return (u - u0) / (u1 - u0); }
};

/// The spans in order of u; they tile [u_min, u_max].
[[nodiscard]] std::vector<CurveSpan> curve_spans(const NurbsCurve& curve);

}  // namespace ddmr::trajectory
