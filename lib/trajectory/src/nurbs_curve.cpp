#include "ddmr/trajectory/nurbs_curve.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

constexpr double kBinomial[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};

}  // namespace

NurbsCurve NurbsCurve::create(int degree, std::vector<Eigen::Vector2d> control_points,
                              std::vector<double> weights, std::vector<double> knots) {
  if (degree < 1 || degree > kMaxDegree) {
    throw CurveError("degree " + std::to_string(degree) + " is outside 1.." +
                     std::to_string(kMaxDegree));
  }
  const std::size_t count = control_points.size();
  if (count < static_cast<std::size_t>(degree) + 1) {
    throw CurveError("a degree-" + std::to_string(degree) + " curve needs at least " +
                     std::to_string(degree + 1) + " control points, got " + std::to_string(count));
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!control_points[i].allFinite()) {
      throw CurveError("control point " + std::to_string(i) + " is not finite");
    }
  }
  if (weights.size() != count) {
    throw CurveError("expected " + std::to_string(count) + " weights, got " +
                     std::to_string(weights.size()));
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(weights[i]) || weights[i] <= 0.0) {
      std::ostringstream msg;
      msg << "weight " << i << " is " << weights[i] << "; weights must be finite and > 0";
      throw CurveError(msg.str());
    }
  }
  const std::size_t expected_knots = count + static_cast<std::size_t>(degree) + 1;
  if (knots.size() != expected_knots) {
    throw CurveError("expected " + std::to_string(expected_knots) +
                     " knots (points + degree + 1), got " + std::to_string(knots.size()));
  }
  for (std::size_t i = 0; i < knots.size(); ++i) {
    if (!std::isfinite(knots[i])) {
      throw CurveError("knot " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && knots[i] < knots[i - 1]) {
      throw CurveError("knots must be non-decreasing: knot " + std::to_string(i) +
                       " is smaller than knot " + std::to_string(i - 1));
    }
  }
  if (!(knots[degree] < knots[count])) {
    throw CurveError("the knot vector leaves an empty parameter domain");
  }
  for (std::size_t i = degree + 1; i < count;) {
    std::size_t j = i;
    while (j < count && knots[j] == knots[i]) {
      ++j;
    }
    if (j - i > static_cast<std::size_t>(degree)) {
      throw CurveError("interior knot " + std::to_string(knots[i]) + " has multiplicity " +
                       std::to_string(j - i) + " > degree");
    }
    i = j;
  }
  double diameter = 0.0;
  for (const auto& p : control_points) {
    diameter = std::max(diameter, (p - control_points.front()).norm());
  }
  if (diameter == 0.0) {
    throw CurveError("all control points coincide: the curve has zero length");
  }

  NurbsCurve curve;
  curve.degree_ = degree;
  curve.control_points_ = std::move(control_points);
  curve.weights_ = std::move(weights);
  curve.knots_ = std::move(knots);
  // |C'| scales with diameter / domain width; 1e-9 of that is far below any real motion.
  curve.vanishing_speed_ = 1e-9 * diameter / (curve.u_max() - curve.u_min());
  return curve;
}

double NurbsCurve::clamp_u(double u) const noexcept {
  if (std::isnan(u)) {
    return u_min();
  }
  return std::clamp(u, u_min(), u_max());
}

Eigen::Vector2d NurbsCurve::point(double u) const noexcept {
  return derivatives(u, 0)[0];
}

CurveDerivatives NurbsCurve::derivatives(double u, int order) const noexcept {
  u = clamp_u(u);
  order = std::clamp(order, 0, kMaxDerivative);
  const int n = static_cast<int>(control_points_.size()) - 1;
  const int span = find_span(n, degree_, u, knots_);
  BasisDerivatives nders{};
  basis_function_derivatives(span, u, degree_, order, knots_, nders);

  // Derivatives of the homogeneous curve: A(k) (weighted point) and w(k) (weight).
  std::array<Eigen::Vector2d, kMaxDerivative + 1> a{};
  std::array<double, kMaxDerivative + 1> w{};
  for (int k = 0; k <= kMaxDerivative; ++k) {
    a[k].setZero();
    w[k] = 0.0;
  }
  for (int k = 0; k <= std::min(order, degree_); ++k) {
    for (int j = 0; j <= degree_; ++j) {
      const int i = span - degree_ + j;
      const double nw = nders[k][j] * weights_[i];
      a[k] += nw * control_points_[i];
      w[k] += nw;
    }
  }
  // A4.2: C(k) = (A(k) - sum_{i=1..k} binom(k,i) w(i) C(k-i)) / w.
  CurveDerivatives c{};
  for (auto& v : c) {
    v.setZero();
  }
  for (int k = 0; k <= order; ++k) {
    Eigen::Vector2d v = a[k];
    for (int i = 1; i <= k; ++i) {
      v -= kBinomial[k][i] * w[i] * c[k - i];
    }
    c[k] = v / w[0];
  }
  return c;
}

double NurbsCurve::curvature(double u) const noexcept {
  u = clamp_u(u);
  CurveDerivatives d = derivatives(u, 2);
  double speed = d[1].norm();
  if (speed < vanishing_speed_) {
    // Step inwards until the first derivative is resolvable (at most ~40 halvings).
    const double mid = 0.5 * (u_min() + u_max());
    double step = 1e-6 * (u_max() - u_min());
    for (int i = 0; i < 40 && speed < vanishing_speed_; ++i, step *= 2.0) {
      d = derivatives(u + (u < mid ? step : -step), 2);
      speed = d[1].norm();
    }
    if (speed < vanishing_speed_) {
      return 0.0;
    }
  }
  return cross(d[1], d[2]) / (speed * speed * speed);
}

double NurbsCurve::heading(double u) const noexcept {
  u = clamp_u(u);
  const CurveDerivatives d = derivatives(u, 3);
  // Near a point where C' vanishes, C'(u) ~ C^(k)(u0) (u - u0)^(k-1) / (k-1)!: approaching
  // it (u < u0) the travel direction is (-1)^(k-1) C^(k), leaving it (u > u0) +C^(k). At the
  // domain start the curve only leaves; elsewhere |C'| grows (C'.C'' > 0) past u0.
  const bool leaving = u <= u_min() || (u < u_max() && d[1].dot(d[2]) > 0.0);
  for (int k = 1; k <= kMaxDerivative; ++k) {
    if (d[k].norm() >= vanishing_speed_) {
      const double sign = (leaving || k % 2 == 1) ? 1.0 : -1.0;
      return std::atan2(sign * d[k].y(), sign * d[k].x());
    }
  }
  return 0.0;
}

double NurbsCurve::heading_rate(double u) const noexcept {
  const CurveDerivatives d = derivatives(u, 3);
  const double speed2 = d[1].squaredNorm();
  if (std::sqrt(speed2) >= vanishing_speed_) {
    return cross(d[1], d[2]) / speed2;
  }
  const double acc2 = d[2].squaredNorm();
  if (acc2 == 0.0) {
    return 0.0;
  }
  return cross(d[2], d[3]) / (2.0 * acc2);
}

}  // namespace ddmr::trajectory
