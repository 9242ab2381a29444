#include "ddmr/trajectory/curve_builder.hpp"

#include <Eigen/LU>
#include <cmath>
#include <set>
#include <utility>

#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {
namespace {

void check_points(const std::vector<Eigen::Vector2d>& points, int degree) {
  if (degree < 1 || degree > kMaxDegree) {
    throw CurveError("degree " + std::to_string(degree) + " is outside 1.." +
                     std::to_string(kMaxDegree));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw CurveError("point " + std::to_string(i + 1) + " is not finite");
    }
  }
  const std::size_t distinct = distinct_point_count(points);
  if (distinct < static_cast<std::size_t>(degree) + 1) {
    throw CurveError("a degree-" + std::to_string(degree) + " curve needs at least " +
                     std::to_string(degree + 1) + " distinct points, got " +
                     std::to_string(distinct));
  }
}

}  // namespace

std::size_t distinct_point_count(const std::vector<Eigen::Vector2d>& points) {
  std::set<std::pair<double, double>> seen;
  for (const auto& p : points) {
    seen.emplace(p.x(), p.y());
  }
  return seen.size();
}

NurbsCurve curve_from_control_points(const std::vector<Eigen::Vector2d>& points, int degree,
                                     const std::vector<double>& weights) {
  check_points(points, degree);
  const int n = static_cast<int>(points.size()) - 1;
  std::vector<double> knots(points.size() + degree + 1, 0.0);
  const int interior = n - degree;  // number of interior knots
  for (int j = 1; j <= interior; ++j) {
    knots[degree + j] = static_cast<double>(j) / (interior + 1);
  }
  for (int j = n + 1; j <= n + degree + 1; ++j) {
    knots[j] = 1.0;
  }
  std::vector<double> w = weights.empty() ? std::vector<double>(points.size(), 1.0) : weights;
  return NurbsCurve::create(degree, points, std::move(w), std::move(knots));
}

NurbsCurve interpolate_points(const std::vector<Eigen::Vector2d>& input, int degree,
                              Parametrization parametrization, std::vector<std::string>& warnings) {
  std::vector<Eigen::Vector2d> q;
  q.reserve(input.size());
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (!q.empty() && input[i] == q.back()) {
      warnings.push_back("point " + std::to_string(i + 1) + " repeats point " + std::to_string(i) +
                         " and was removed (interpolation needs distinct "
                         "consecutive points)");
      continue;
    }
    q.push_back(input[i]);
  }
  check_points(q, degree);
  const int n = static_cast<int>(q.size()) - 1;
  const double exponent = parametrization == Parametrization::kCentripetal ? 0.5 : 1.0;

  // Parameters u_bar (eq. 9.4-9.6).
  std::vector<double> chord(q.size(), 0.0);
  double total = 0.0;
  for (int k = 1; k <= n; ++k) {
    chord[k] = std::pow((q[k] - q[k - 1]).norm(), exponent);
    total += chord[k];
  }
  std::vector<double> ubar(q.size(), 0.0);
  for (int k = 1; k <= n; ++k) {
    ubar[k] = ubar[k - 1] + chord[k] / total;
  }
  ubar[n] = 1.0;

  // Knots by averaging (eq. 9.8).
  std::vector<double> knots(q.size() + degree + 1, 0.0);
  for (int j = 1; j <= n - degree; ++j) {
    double sum = 0.0;
    for (int i = j; i <= j + degree - 1; ++i) {
      sum += ubar[i];
    }
    knots[j + degree] = sum / degree;
  }
  for (int j = n + 1; j <= n + degree + 1; ++j) {
    knots[j] = 1.0;
  }

  // Solve N P = Q, one row per data point.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int k = 0; k <= n; ++k) {
    const int span = find_span(n, degree, ubar[k], knots);
    BasisRow basis{};
    basis_functions(span, ubar[k], degree, knots, basis);
    for (int j = 0; j <= degree; ++j) {
      a(k, span - degree + j) = basis[j];
    }
  }
  Eigen::MatrixXd rhs(n + 1, 2);
  for (int k = 0; k <= n; ++k) {
    rhs.row(k) = q[k].transpose();
  }
  const Eigen::MatrixXd solution = a.partialPivLu().solve(rhs);
  if (!solution.allFinite()) {
    throw CurveError("the interpolation system is singular for these points");
  }
  std::vector<Eigen::Vector2d> control(q.size());
  for (int k = 0; k <= n; ++k) {
    control[k] = solution.row(k).transpose();
  }
  return NurbsCurve::create(degree, std::move(control), std::vector<double>(q.size(), 1.0),
                            std::move(knots));
}

}  // namespace ddmr::trajectory
