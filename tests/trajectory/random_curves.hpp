#pragma once

// Seeded random NURBS curves for the trajectory tests: every degree 1-5, rational weights
// (0.2-5), uniform and random knots, knots of multiplicity p (C0 corners) and repeated
// control points (C' vanishing, cusps).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory::test {

struct RandomCurve {
  NurbsCurve curve;
  std::string description;
};

/// Curve `index` of the stream `rng`; the degree is 1 + index % 5.
inline RandomCurve random_curve(std::mt19937_64& rng, int index) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const int degree = 1 + index % 5;
  const int count = degree + 1 + static_cast<int>(uni(rng) * 6);
  std::vector<Eigen::Vector2d> points;
  Eigen::Vector2d p(0, 0);
  double heading = 0.0;
  for (int i = 0; i < count; ++i) {
    points.push_back(p);
    heading += (uni(rng) - 0.5) * 5.0;  // up to +-143 deg between legs
    p += (0.1 + 0.4 * uni(rng)) * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  }
  std::ostringstream what;
  what << "curve " << index << ": degree " << degree;
  if (uni(rng) < 0.3) {
    const int j = static_cast<int>(uni(rng) * static_cast<double>(points.size()));
    const int copies = 1 + static_cast<int>(uni(rng) * degree);
    points.insert(points.begin() + j, copies, points[j]);
    what << ", point " << j << " repeated " << copies << "x";
  }
  std::vector<double> weights(points.size(), 1.0);
  if (uni(rng) < 0.7) {
    for (double& w : weights) {
      w = std::exp((2.0 * uni(rng) - 1.0) * std::log(5.0));
    }
    what << ", rational";
  }
  const int n = static_cast<int>(points.size()) - 1;
  const int interior = n - degree;
  std::vector<double> inner(static_cast<std::size_t>(interior));
  const bool uniform = uni(rng) < 0.5;
  for (int j = 0; j < interior; ++j) {
    inner[j] = uniform ? (j + 1.0) / (interior + 1) : uni(rng);
  }
  std::sort(inner.begin(), inner.end());
  if (!uniform && interior >= degree && uni(rng) < 0.5) {
    const int j = static_cast<int>(uni(rng) * (interior - degree + 1));
    for (int k = 1; k < degree; ++k) {
      inner[j + k] = inner[j];
    }
    what << ", a knot of multiplicity " << degree;
  }
  what << (uniform ? ", uniform knots" : ", random knots");
  std::vector<double> knots(points.size() + degree + 1, 0.0);
  for (int j = 0; j < interior; ++j) {
    knots[degree + 1 + j] = inner[j];
  }
  for (int j = n + 1; j <= n + degree + 1; ++j) {
    knots[j] = 1.0;
  }
  return {NurbsCurve::create(degree, points, weights, knots), what.str()};
}

/// Curve `index` of random_curve with a near-cusp: one control point moved to within
/// 1e-4 .. 1e-9 m (log-uniform) of its predecessor, in a random direction. The curve stays
/// regular, but |C'| nearly vanishes there and |kappa| reaches 1e6 .. 1e15 /m over a stretch
/// far shorter than any grid: no tangent break, so the profile must crawl through it.
inline RandomCurve random_near_cusp_curve(std::mt19937_64& rng, int index) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const RandomCurve rc = random_curve(rng, index);
  std::vector<Eigen::Vector2d> points = rc.curve.control_points();
  const int j = 1 + static_cast<int>(uni(rng) * static_cast<double>(points.size() - 2));
  const double offset_m = std::pow(10.0, -4.0 - 5.0 * uni(rng));
  const double direction = 2.0 * 3.141592653589793 * uni(rng);
  points[j] = points[j - 1] + offset_m * Eigen::Vector2d(std::cos(direction), std::sin(direction));
  std::ostringstream what;
  what << rc.description << ", point " << j << " within " << offset_m << " m of the one before";
  return {NurbsCurve::create(rc.curve.degree(), points, rc.curve.weights(), rc.curve.knots()),
          what.str()};
}

}  // namespace ddmr::trajectory::test
