#pragma once

// Arc length s(u) of a NurbsCurve and its inverse u(s). Built once (allocates a table of
// piece boundaries); queries are noexcept and allocation-free.

#include <vector>

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

class ArcLength {
 public:
  /// Integrates |C'(u)| by 10-point Gauss-Legendre quadrature on `pieces_per_span` equal
  /// pieces of every non-empty knot span (polynomial pieces are smooth inside a span, so
  /// the quadrature converges fast there).
  explicit ArcLength(NurbsCurve curve, int pieces_per_span = 8);

  [[nodiscard]] const NurbsCurve& curve() const noexcept { return curve_; }
  [[nodiscard]] double total_m() const noexcept { return s_breaks_.back(); }

  /// s(u): arc length from the start of the domain to u (u clamped to the domain).
  [[nodiscard]] double length_at(double u) const noexcept;

  /// u(s) for s in [0, total] (clamped): Newton on s(u) - s = 0, falling back to
  /// bisection where a step leaves its bracket or |C'| vanishes. |s(u(s)) - s| <= 1e-12 L.
  [[nodiscard]] double parameter_at(double s) const noexcept;

 private:
  [[nodiscard]] double integrate(double a, double b) const noexcept;

  NurbsCurve curve_;
  std::vector<double> u_breaks_;
  std::vector<double> s_breaks_;
};

}  // namespace ddmr::trajectory
