#include "ddmr/trajectory/arc_length.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ddmr/trajectory/curve_builder.hpp"
#include "de_boor.hpp"
#include "random_curves.hpp"

namespace ddmr::trajectory {
namespace {

constexpr double kPi = std::numbers::pi;

NurbsCurve quarter_circle() {
  return NurbsCurve::create(2, {{1, 0}, {1, 1}, {0, 1}}, {1, 1, 2}, {0, 0, 0, 1, 1, 1});
}

/// A rational quadratic Bezier evaluated from its definition.
Eigen::Vector2d bezier2(const Eigen::Vector2d p[3], const double w[3], double u) {
  const double b[3] = {(1 - u) * (1 - u), 2 * u * (1 - u), u * u};
  Eigen::Vector2d num = Eigen::Vector2d::Zero();
  double den = 0.0;
  for (int i = 0; i < 3; ++i) {
    num += b[i] * w[i] * p[i];
    den += b[i] * w[i];
  }
  return num / den;
}

TEST(ArcLength, QuarterCircleIsPiOverTwo) {
  const ArcLength arc(quarter_circle());
  EXPECT_NEAR(arc.total_m(), kPi / 2, 1e-12);
}

TEST(ArcLength, MatchesTheClosedFormAngle) {
  // On the unit circle, s(u) is the angle of C(u): atan2(2u, 1-u^2) = 2 atan(u).
  const ArcLength arc(quarter_circle());
  for (double u = 0.0; u <= 1.0; u += 0.05) {
    EXPECT_NEAR(arc.length_at(u), 2 * std::atan(u), 1e-12) << "u=" << u;
  }
}

TEST(ArcLength, InverseRecoversTheParameter) {
  const ArcLength arc(quarter_circle());
  for (double s = 0.0; s <= kPi / 2; s += 0.01) {
    // Closed form: u(s) = tan(s / 2).
    EXPECT_NEAR(arc.parameter_at(s), std::tan(s / 2), 1e-11) << "s=" << s;
  }
  EXPECT_EQ(arc.parameter_at(-1.0), 0.0);
  EXPECT_EQ(arc.parameter_at(10.0), 1.0);
}

TEST(ArcLength, StraightLineWithRepeatedEndPoint) {
  // Control points on a line: length is exactly the distance, even with C' = 0 at the end.
  const NurbsCurve c = curve_from_control_points({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 0}}, 3);
  const ArcLength arc(c);
  EXPECT_NEAR(arc.total_m(), 3.0, 1e-12);
  for (double s : {0.1, 1.0, 2.5, 2.999, 3.0}) {
    EXPECT_NEAR(c.point(arc.parameter_at(s)).x(), s, 1e-10) << "s=" << s;
  }
}

// Circle arcs as rational quadratics: P0, P2 at angles -phi, +phi on radius R, P1 where the
// tangents meet, w1 = cos(phi) (The NURBS Book eq. 7.33). Scaling the weights by rho^i
// keeps the arc but crowds its parameter towards one end (|C'| varies by rho^2), which a
// fixed quadrature rule does not resolve. s(u) = R (angle of C(u) + phi).
TEST(ArcLength, CircleArcsToTheStatedTolerance) {
  for (double radius : {0.5, 3.0}) {
    for (double phi : {0.3, 0.8, 1.3}) {
      for (double rho : {1.0, 20.0, 100.0}) {
        const Eigen::Vector2d p[3] = {radius * Eigen::Vector2d(std::cos(phi), -std::sin(phi)),
                                      Eigen::Vector2d(radius / std::cos(phi), 0.0),
                                      radius * Eigen::Vector2d(std::cos(phi), std::sin(phi))};
        const double w[3] = {1.0, std::cos(phi) * rho, rho * rho};
        const NurbsCurve c =
            NurbsCurve::create(2, {p[0], p[1], p[2]}, {w[0], w[1], w[2]}, {0, 0, 0, 1, 1, 1});
        const ArcLength arc(c);
        const double length = 2 * phi * radius;
        const double tolerance = ArcLength::kDefaultTolerance * length;
        EXPECT_NEAR(arc.total_m(), length, tolerance)
            << "R=" << radius << " phi=" << phi << " rho=" << rho;
        for (double u = 0.0; u <= 1.0; u += 1.0 / 64) {
          const Eigen::Vector2d q = bezier2(p, w, u);
          const double s = radius * (std::atan2(q.y(), q.x()) + phi);
          EXPECT_NEAR(arc.length_at(u), s, tolerance)
              << "R=" << radius << " phi=" << phi << " rho=" << rho << " u=" << u;
          const Eigen::Vector2d back = c.point(arc.parameter_at(s));
          EXPECT_NEAR(radius * (std::atan2(back.y(), back.x()) + phi), s, tolerance + 1e-12);
        }
      }
    }
  }
}

TEST(ArcLength, FullCircle) {
  // The 9-point rational quadratic circle (The NURBS Book Ex. 7.2), radius 2.
  const double w = std::sqrt(0.5);
  std::vector<Eigen::Vector2d> p{{2, 0},   {2, 2},  {0, 2},  {-2, 2}, {-2, 0},
                                 {-2, -2}, {0, -2}, {2, -2}, {2, 0}};
  const NurbsCurve c = NurbsCurve::create(2, p, {1, w, 1, w, 1, w, 1, w, 1},
                                          {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1});
  const ArcLength arc(c);
  EXPECT_NEAR(arc.total_m(), 4 * kPi, ArcLength::kDefaultTolerance * 4 * kPi);
  EXPECT_NEAR(arc.length_at(0.5), 2 * kPi, ArcLength::kDefaultTolerance * 4 * kPi);
}

TEST(ArcLength, StraightLineWithARationalParametrization) {
  // Collinear control points with uneven weights: s(u) = x(u), evaluated here from the
  // definition of a rational Bezier curve.
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, 0}, {1.5, 0}, {4, 0}};
  const std::vector<double> w{1, 3, 0.5, 2};
  const NurbsCurve c = NurbsCurve::create(3, p, w, {0, 0, 0, 0, 1, 1, 1, 1});
  const ArcLength arc(c);
  const double tolerance = ArcLength::kDefaultTolerance * 4.0;
  EXPECT_NEAR(arc.total_m(), 4.0, tolerance);
  for (double u = 0.0; u <= 1.0; u += 1.0 / 32) {
    const double b[4] = {std::pow(1 - u, 3), 3 * u * (1 - u) * (1 - u), 3 * u * u * (1 - u),
                         u * u * u};
    double num = 0.0;
    double den = 0.0;
    for (int i = 0; i < 4; ++i) {
      num += b[i] * w[i] * p[i].x();
      den += b[i] * w[i];
    }
    EXPECT_NEAR(arc.length_at(u), num / den, tolerance) << "u=" << u;
  }
}

TEST(ArcLength, ParabolaClosedForm) {
  // y = x^2 for x in [-1, 2] as a quadratic Bezier: P1 = ((x0 + x1)/2, x0 x1), so that
  // x(u) = x0 + (x1 - x0) u. Length from x0: F(x) - F(x0), F = x sqrt(1 + 4x^2)/2 + asinh(2x)/4.
  const double x0 = -1.0;
  const double x1 = 2.0;
  const NurbsCurve c =
      curve_from_control_points({{x0, x0 * x0}, {0.5 * (x0 + x1), x0 * x1}, {x1, x1 * x1}}, 2);
  auto f = [](double x) { return 0.5 * x * std::sqrt(1 + 4 * x * x) + 0.25 * std::asinh(2 * x); };
  const ArcLength arc(c);
  const double length = f(x1) - f(x0);
  const double tolerance = ArcLength::kDefaultTolerance * length;
  EXPECT_NEAR(arc.total_m(), length, tolerance);
  for (double u = 0.0; u <= 1.0; u += 1.0 / 32) {
    EXPECT_NEAR(arc.length_at(u), f(x0 + (x1 - x0) * u) - f(x0), tolerance) << "u=" << u;
    EXPECT_NEAR(arc.length_at(arc.parameter_at(arc.length_at(u))), arc.length_at(u), 1e-12);
  }
}

/// Adaptive Simpson on |C'| from the tests' de Boor evaluation, per knot span.
double reference_length(const NurbsCurve& c, double a, double b, double fa, double fm, double fb,
                        double whole, double tolerance, int depth) {
  const double m = 0.5 * (a + b);
  const double flm = test::de_boor_jet(c, 0.5 * (a + m), 1).d1.norm();
  const double frm = test::de_boor_jet(c, 0.5 * (m + b), 1).d1.norm();
  const double left = (m - a) / 6 * (fa + 4 * flm + fm);
  const double right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth == 0 || std::abs(left + right - whole) <= 15 * tolerance) {
    return left + right + (left + right - whole) / 15;
  }
  return reference_length(c, a, m, fa, flm, fm, left, 0.5 * tolerance, depth - 1) +
         reference_length(c, m, b, fm, frm, fb, right, 0.5 * tolerance, depth - 1);
}

TEST(ArcLength, RandomCurvesAgreeWithAnIndependentIntegration) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20; ++i) {
    const test::RandomCurve rc = test::random_curve(rng, i);
    const NurbsCurve& c = rc.curve;
    const ArcLength arc(c);
    double expected = 0.0;
    const auto& k = c.knots();
    for (std::size_t j = c.degree(); j + 1 < k.size() - c.degree(); ++j) {
      if (!(k[j + 1] > k[j])) {
        continue;
      }
      for (int piece = 0; piece < 16; ++piece) {
        const double a = k[j] + (k[j + 1] - k[j]) * piece / 16.0;
        const double b = piece == 15 ? k[j + 1] : k[j] + (k[j + 1] - k[j]) * (piece + 1) / 16.0;
        const double fa = test::de_boor_jet(c, a, +1).d1.norm();
        const double fb = test::de_boor_jet(c, b, -1).d1.norm();
        const double fm = test::de_boor_jet(c, 0.5 * (a + b), +1).d1.norm();
        expected +=
            reference_length(c, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), 1e-14, 30);
      }
    }
    EXPECT_NEAR(arc.total_m(), expected, ArcLength::kDefaultTolerance * expected) << rc.description;
  }
}

}  // namespace
}  // namespace ddmr::trajectory
