#pragma once

// Certified upper bounds of |kappa| and |C'| over parameter intervals, for profiles that
// must keep their limits at every instant and not only at sampled points.
//
// Within a span, kappa^2 = w^4 (N x N')^2 / |N|^6 and |dC/dt|^2 = |N|^2 / w^4 (CurveSpan's N)
// are ratios p/q of polynomials of equal degree. Written in Bernstein form on an interval
// with every q_i > 0, p/q <= max_i p_i/q_i there (p = sum (p_i/q_i) q_i B_i). The end
// coefficients are the exact one-sided values at the interval's ends, and the bound
// converges to the true maximum quadratically under bisection, which is how it is
// tightened. Start-up only: allocates.

#include <cstddef>
#include <vector>

#include "ddmr/trajectory/curve_span.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

class CurveBounds {
 public:
  explicit CurveBounds(const NurbsCurve& curve);

  [[nodiscard]] const std::vector<CurveSpan>& spans() const noexcept { return spans_; }

  /// The span that holds [u0, u1] (the one holding its midpoint).
  [[nodiscard]] std::size_t span_index(double u0, double u1) const noexcept;

  /// K >= |kappa(u)| for every u in [u0, u1], an interval inside one span (at a knot the
  /// value from inside the interval counts). Bisection stops once K is within 0.1 % of
  /// kappa^2's largest value at the pieces' ends (or below 1e-6 1/m), so K exceeds the true
  /// maximum by at most ~0.05 %. +inf when C' vanishes in [u0, u1] (kappa unbounded).
  [[nodiscard]] double max_abs_curvature(double u0, double u1) const;

  /// max over the domain of |C'(u)|, from above: certified, and within 1e-10 (relative) of
  /// the true maximum. One-sided values at every knot count.
  [[nodiscard]] double max_parametric_speed() const;

 private:
  struct SpanSquares {
    BernsteinPolynomial kappa_num;  ///< w^4 (N x N')^2
    BernsteinPolynomial kappa_den;  ///< |N|^6
    BernsteinPolynomial speed_num;  ///< |N|^2, elevated to the degree of w^4
    BernsteinPolynomial speed_den;  ///< w^4
  };
  std::vector<CurveSpan> spans_;
  std::vector<SpanSquares> squares_;
};

}  // namespace ddmr::trajectory
