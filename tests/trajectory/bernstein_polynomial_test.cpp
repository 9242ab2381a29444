#include "ddmr/trajectory/bernstein_polynomial.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ddmr::trajectory {
namespace {

// p(t) = 1 - 3t + 2t^3 in Bernstein form of degree 3: c_i = sum_j C(i,j)/C(3,j) a_j with
// power coefficients a = (1, -3, 0, 2): c = (1, 0, -1, 0).
BernsteinPolynomial cubic() {
  return BernsteinPolynomial({1.0, 0.0, -1.0, 0.0});
}
double cubic_power(double t) {
  return 1.0 - 3.0 * t + 2.0 * t * t * t;
}

TEST(BernsteinPolynomial, EvaluatesThePowerForm) {
  for (double t = -0.5; t <= 1.5; t += 0.125) {
    EXPECT_NEAR(cubic()(t), cubic_power(t), 1e-14) << "t=" << t;
  }
}

TEST(BernsteinPolynomial, DerivativeProductAndSum) {
  const BernsteinPolynomial d = cubic().derivative();
  const BernsteinPolynomial sq = cubic() * cubic();
  const BernsteinPolynomial line({2.0, 5.0});  // 2 + 3t
  const BernsteinPolynomial sum = cubic() + line;
  const BernsteinPolynomial diff = cubic() - line;
  EXPECT_EQ(d.degree(), 2);
  EXPECT_EQ(sq.degree(), 6);
  EXPECT_EQ(sum.degree(), 3);
  for (double t = 0.0; t <= 1.0; t += 0.1) {
    EXPECT_NEAR(d(t), -3.0 + 6.0 * t * t, 1e-13);
    EXPECT_NEAR(sq(t), cubic_power(t) * cubic_power(t), 1e-13);
    EXPECT_NEAR(sum(t), cubic_power(t) + 2.0 + 3.0 * t, 1e-13);
    EXPECT_NEAR(diff(t), cubic_power(t) - 2.0 - 3.0 * t, 1e-13);
    EXPECT_NEAR((2.5 * cubic())(t), 2.5 * cubic_power(t), 1e-13);
  }
  EXPECT_EQ(BernsteinPolynomial({4.0}).derivative()(0.3), 0.0);
}

TEST(BernsteinPolynomial, ElevationKeepsTheValues) {
  const BernsteinPolynomial e = cubic().elevated(7);
  EXPECT_EQ(e.degree(), 7);
  for (double t = 0.0; t <= 1.0; t += 0.1) {
    EXPECT_NEAR(e(t), cubic_power(t), 1e-14);
  }
  // Elevation moves the coefficients towards the graph (here the extremes towards 1 and
  // the minimum 1 - sqrt(2) at t = 1/sqrt(2)).
  EXPECT_GE(e.min_coefficient(), cubic().min_coefficient());
}

TEST(BernsteinPolynomial, RestrictionAndSplit) {
  const BernsteinPolynomial r = cubic().restricted(0.2, 0.7);
  for (double s = 0.0; s <= 1.0; s += 0.1) {
    EXPECT_NEAR(r(s), cubic_power(0.2 + 0.5 * s), 1e-14);
  }
  // End coefficients are the end values.
  EXPECT_NEAR(r.coefficients().front(), cubic_power(0.2), 1e-15);
  EXPECT_NEAR(r.coefficients().back(), cubic_power(0.7), 1e-15);
  const auto [left, right] = cubic().split(0.3);
  EXPECT_NEAR(left(0.5), cubic_power(0.15), 1e-15);
  EXPECT_NEAR(right(0.5), cubic_power(0.65), 1e-15);
  // The convex hull property: every value lies between the extreme coefficients.
  for (double s = 0.0; s <= 1.0; s += 0.01) {
    EXPECT_LE(r(s), r.max_coefficient() + 1e-15);
    EXPECT_GE(r(s), r.min_coefficient() - 1e-15);
  }
}

}  // namespace
}  // namespace ddmr::trajectory
