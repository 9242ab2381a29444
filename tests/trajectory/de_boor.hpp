#pragma once

// An evaluation of a NURBS curve for the tests that shares nothing with lib/trajectory but
// the curve's data: de Boor's algorithm on the homogeneous control points, the derivatives
// from the derivative curves' control points (The NURBS Book eq. 3.8), then the quotient
// rule. At a knot, `side` picks the limit: +1 from above, -1 from below.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory::test {

struct Jet {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Vector2d d1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d d2 = Eigen::Vector2d::Zero();
};

inline Jet de_boor_jet(const NurbsCurve& c, double u, int side) {
  const auto& knots = c.knots();
  const int p = c.degree();
  const int n = static_cast<int>(c.control_points().size()) - 1;
  u = std::clamp(u, c.u_min(), c.u_max());
  // The span k with knots[k] <= u < knots[k+1] (side +1) or knots[k] < u <= knots[k+1].
  int k = p;
  while (k < n && (side > 0 ? knots[k + 1] <= u : knots[k + 1] < u)) {
    ++k;
  }
  while (k < n && !(knots[k + 1] > knots[k])) {
    ++k;
  }
  // The p + 1 homogeneous points of the span, then the derivative curves' points:
  // level r, entry j holds P^(r) with basis N_{k-p+j, p-r} (j = r..p).
  std::array<std::array<Eigen::Vector3d, 10>, 3> level{};
  for (int j = 0; j <= p; ++j) {
    const int i = k - p + j;
    const double w = c.weights()[i];
    level[0][j] = Eigen::Vector3d(w * c.control_points()[i].x(), w * c.control_points()[i].y(), w);
  }
  for (int r = 1; r <= 2; ++r) {
    for (int j = r; j <= p; ++j) {
      const int i =
          k - p + j - r;  // P^(r)_i = (p-r+1) (P^(r-1)_{i+1} - P^(r-1)_i) / (U_{i+p+1} - U_{i+r})
      const double den = knots[i + p + 1] - knots[i + r];
      level[r][j] =
          den > 0.0 ? Eigen::Vector3d((p - r + 1) * (level[r - 1][j] - level[r - 1][j - 1]) / den)
                    : Eigen::Vector3d::Zero();
    }
  }
  auto de_boor = [&](int r) -> Eigen::Vector3d {
    const int q = p - r;  // degree of the r-th derivative curve; its points are level[r][r..p]
    if (q < 0) {
      return Eigen::Vector3d::Zero();
    }
    std::array<Eigen::Vector3d, 10> d{};
    for (int j = 0; j <= q; ++j) {
      d[j] = level[r][j + r];
    }
    for (int s = 1; s <= q; ++s) {
      for (int j = q; j >= s; --j) {
        const double a = (u - knots[j + k - q]) / (knots[j + 1 + k - s] - knots[j + k - q]);
        d[j] = (1.0 - a) * d[j - 1] + a * d[j];
      }
    }
    return d[q];
  };
  const Eigen::Vector3d a0 = de_boor(0);
  const Eigen::Vector3d a1 = de_boor(1);
  const Eigen::Vector3d a2 = de_boor(2);
  Jet jet;
  jet.p = a0.head<2>() / a0.z();
  jet.d1 = (a1.head<2>() - a1.z() * jet.p) / a0.z();
  jet.d2 = (a2.head<2>() - 2.0 * a1.z() * jet.d1 - a2.z() * jet.p) / a0.z();
  return jet;
}

/// |C'(u)| from the given side.
inline double parametric_speed(const NurbsCurve& c, double u, int side) {
  return de_boor_jet(c, u, side).d1.norm();
}

/// Signed curvature from the given side.
inline double curvature(const NurbsCurve& c, double u, int side) {
  const Jet j = de_boor_jet(c, u, side);
  const double speed = j.d1.norm();
  return (j.d1.x() * j.d2.y() - j.d1.y() * j.d2.x()) / (speed * speed * speed);
}

/// The larger |kappa| of the two sides at a knot, |kappa| elsewhere.
inline double abs_curvature(const NurbsCurve& c, double u) {
  const bool knot = std::binary_search(c.knots().begin(), c.knots().end(), u);
  const double right = std::abs(curvature(c, u, +1));
  return knot ? std::max(right, std::abs(curvature(c, u, -1))) : right;
}

}  // namespace ddmr::trajectory::test
