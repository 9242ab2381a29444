#pragma once

// A planar NURBS curve C(u) = sum N_i,p(u) w_i P_i / sum N_i,p(u) w_i.
// Built once at start-up (allocates, may throw CurveError); evaluated in the control
// loop (noexcept, no allocation).

#include <Eigen/Core>
#include <array>
#include <vector>

#include "ddmr/trajectory/nurbs_basis.hpp"

namespace ddmr::trajectory {

/// C(u), C'(u), C''(u), C'''(u): entry k is the k-th derivative with respect to u.
using CurveDerivatives = std::array<Eigen::Vector2d, kMaxDerivative + 1>;

class NurbsCurve {
 public:
  /// Validates and builds a curve. Throws CurveError when: the degree is outside 1..9;
  /// there are fewer than degree+1 control points or all of them coincide; a weight is
  /// <= 0; the knot vector has the wrong count (n+p+2), decreases, has an interior knot of
  /// multiplicity > p, or an empty domain; or any number is NaN or inf.
  static NurbsCurve create(int degree, std::vector<Eigen::Vector2d> control_points,
                           std::vector<double> weights, std::vector<double> knots);

  [[nodiscard]] int degree() const noexcept { return degree_; }
  [[nodiscard]] double u_min() const noexcept { return knots_[degree_]; }
  [[nodiscard]] double u_max() const noexcept { return knots_[control_points_.size()]; }
  [[nodiscard]] const std::vector<Eigen::Vector2d>& control_points() const noexcept {
    return control_points_;
  }
  [[nodiscard]] const std::vector<double>& weights() const noexcept { return weights_; }
  [[nodiscard]] const std::vector<double>& knots() const noexcept { return knots_; }

  /// A4.1: the point at u (u is clamped to the domain). Real-time safe.
  [[nodiscard]] Eigen::Vector2d point(double u) const noexcept;

  /// A4.2: the point and its derivatives up to `order` (<= 3); higher entries are zero.
  /// Real-time safe.
  [[nodiscard]] CurveDerivatives derivatives(double u, int order = kMaxDerivative) const noexcept;

  /// Signed curvature (x'y'' - y'x'') / |C'|^3, positive when turning left. Where C'
  /// vanishes (a repeated end control point) the true curvature is unbounded; the value
  /// at the nearest parameter where |C'| is resolvable is returned, so it stays finite.
  [[nodiscard]] double curvature(double u) const noexcept;

  /// The tangent heading in (-pi, pi]. Where C' vanishes, the direction comes from the
  /// first derivative that does not, with the sign of the direction of travel.
  [[nodiscard]] double heading(double u) const noexcept;

  /// d(heading)/du = (x'y'' - y'x'') / |C'|^2. Finite even where C' vanishes (its limit
  /// (C'' x C''') / (2 |C''|^2) is used there): the desired yaw rate is this times du/dt.
  [[nodiscard]] double heading_rate(double u) const noexcept;

  /// Below this |C'| the first derivative counts as vanished.
  [[nodiscard]] double vanishing_speed() const noexcept { return vanishing_speed_; }

 private:
  NurbsCurve() = default;
  [[nodiscard]] double clamp_u(double u) const noexcept;

  int degree_ = 0;
  std::vector<Eigen::Vector2d> control_points_;
  std::vector<double> weights_;
  std::vector<double> knots_;
  double vanishing_speed_ = 0.0;
};

}  // namespace ddmr::trajectory
