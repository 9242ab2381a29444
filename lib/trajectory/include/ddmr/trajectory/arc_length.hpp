#pragma once

// Arc length s(u) of a NurbsCurve and its inverse u(s), to a stated tolerance. Built once
// (allocates a table of pieces); queries are noexcept and allocation-free.

#include <vector>

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

class ArcLength {
 public:
  /// Default error bound: 1e-9 m per metre of curve.
  static constexpr double kDefaultTolerance = 1e-9;

  /// Integrates |C'(u)| by adaptive Gauss-Kronrod quadrature (7/15 points) on every
  /// non-empty knot span (|C'| is smooth inside a span, kinked at knots), bisecting each
  /// piece until its estimated error |K15 - G7| is below a tenth of its share (by
  /// parameter width) of tolerance_per_m x the length. Each query then stays within
  /// tolerance_per_m x total_m() of the true length. The |K15 - G7| estimate is
  /// pessimistic for smooth integrands, so the actual error is usually far smaller.
  explicit ArcLength(NurbsCurve curve, double tolerance_per_m = kDefaultTolerance);

  [[nodiscard]] const NurbsCurve& curve() const noexcept { return curve_; }
  [[nodiscard]] double total_m() const noexcept { return s_breaks_.back(); }
  [[nodiscard]] double tolerance_per_m() const noexcept { return tolerance_per_m_; }

  /// s(u): arc length from the start of the domain to u (u clamped to the domain).
  [[nodiscard]] double length_at(double u) const noexcept;

  /// u(s) for s in [0, total] (clamped): Newton on s(u) - s = 0, falling back to
  /// bisection where a step leaves its bracket or |C'| vanishes. |s(u(s)) - s| <= 1e-13 L.
  [[nodiscard]] double parameter_at(double s) const noexcept;

 private:
  [[nodiscard]] double integrate(double a, double b) const noexcept;
  [[nodiscard]] double integrate(double a, double b, double& error) const noexcept;

  NurbsCurve curve_;
  double tolerance_per_m_;
  std::vector<double> u_breaks_;
  std::vector<double> s_breaks_;
};

}  // namespace ddmr::trajectory
