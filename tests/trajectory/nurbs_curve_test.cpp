#include "ddmr/trajectory/nurbs_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "ddmr/trajectory/curve_builder.hpp"
#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {
namespace {

// The rational quadratic quarter circle: P = (1,0),(1,1),(0,1), w = (1,1,2), U = {0,0,0,1,1,1}.
// Closed form C(u) = ((1-u^2)/(1+u^2), 2u/(1+u^2)) (The NURBS Book Ex. 7.1 family).
NurbsCurve quarter_circle() {
  return NurbsCurve::create(2, {{1, 0}, {1, 1}, {0, 1}}, {1, 1, 2}, {0, 0, 0, 1, 1, 1});
}

Eigen::Vector2d closed_form(double u) {
  const double d = 1 + u * u;
  return {(1 - u * u) / d, 2 * u / d};
}
Eigen::Vector2d closed_form_d1(double u) {
  const double d = (1 + u * u) * (1 + u * u);
  return {-4 * u / d, 2 * (1 - u * u) / d};
}
Eigen::Vector2d closed_form_d2(double u) {
  const double d = std::pow(1 + u * u, 3);
  return {(12 * u * u - 4) / d, (4 * u * u * u - 12 * u) / d};
}

TEST(NurbsCurve, QuarterCircleMatchesClosedForm) {
  const NurbsCurve c = quarter_circle();
  for (double u = 0.0; u <= 1.0; u += 0.0625) {
    const CurveDerivatives d = c.derivatives(u, 3);
    EXPECT_NEAR((d[0] - closed_form(u)).norm(), 0.0, 1e-14) << "u=" << u;
    EXPECT_NEAR((d[1] - closed_form_d1(u)).norm(), 0.0, 1e-13) << "u=" << u;
    EXPECT_NEAR((d[2] - closed_form_d2(u)).norm(), 0.0, 1e-12) << "u=" << u;
    // Third derivative against a central difference of the closed-form second derivative.
    const double h = 1e-5;
    const Eigen::Vector2d d3 = (closed_form_d2(u + h) - closed_form_d2(u - h)) / (2 * h);
    EXPECT_NEAR((d[3] - d3).norm(), 0.0, 1e-6) << "u=" << u;
    EXPECT_NEAR(d[0].norm(), 1.0, 1e-14);
  }
}

TEST(NurbsCurve, QuarterCircleCurvatureIsOneAndHeadingIsTangent) {
  const NurbsCurve c = quarter_circle();
  for (double u = 0.0; u <= 1.0; u += 0.125) {
    EXPECT_NEAR(c.curvature(u), 1.0, 1e-12);  // unit circle, counter-clockwise
    const double angle = std::atan2(closed_form(u).y(), closed_form(u).x());
    EXPECT_NEAR(c.heading(u), angle + std::numbers::pi / 2, 1e-12);
    // heading_rate = kappa |C'|
    EXPECT_NEAR(c.heading_rate(u), closed_form_d1(u).norm(), 1e-12);
  }
}

TEST(NurbsCurve, ClockwiseCurvatureIsNegative) {
  const NurbsCurve c =
      NurbsCurve::create(2, {{0, 1}, {1, 1}, {1, 0}}, {2, 1, 1}, {0, 0, 0, 1, 1, 1});
  EXPECT_NEAR(c.curvature(0.3), -1.0, 1e-12);
}

TEST(NurbsCurve, RejectsBadInput) {
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, 0}, {2, 1}};
  const std::vector<double> w{1, 1, 1};
  const std::vector<double> u{0, 0, 0, 1, 1, 1};
  EXPECT_NO_THROW((void)NurbsCurve::create(2, p, w, u));
  EXPECT_THROW((void)NurbsCurve::create(0, p, w, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(10, p, w, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(3, p, w, {0, 0, 0, 0, 1, 1, 1}), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, {1, 0, 1}, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, {1, -1, 1}, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, {1, 1}, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, w, {0, 0, 0, 1, 1}), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, w, {0, 0, 1, 0, 1, 1}), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, w, {0, 0, 0, 0, 0, 0}), CurveError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)NurbsCurve::create(2, {{0, 0}, {nan, 0}, {2, 1}}, w, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, {{0, 0}, {1, inf}, {2, 1}}, w, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, {1, nan, 1}, u), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, p, w, {0, 0, 0, nan, 1, 1}), CurveError);
  EXPECT_THROW((void)NurbsCurve::create(2, {{1, 1}, {1, 1}, {1, 1}}, w, u), CurveError);
}

TEST(NurbsCurve, EvaluationNeverReturnsNaN) {
  const NurbsCurve c = quarter_circle();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(c.point(nan).allFinite());
  EXPECT_TRUE(c.point(-5.0).isApprox(Eigen::Vector2d(1, 0)));
  EXPECT_TRUE(c.point(7.0).isApprox(Eigen::Vector2d(0, 1)));
}

// A clamped cubic whose last two control points coincide, like Table I's A13 = A14:
// C'(1) = 0, so the heading must come from C'' with the sign of travel.
TEST(NurbsCurve, HeadingAtRepeatedEndPointFollowsTheTravelDirection) {
  const NurbsCurve c = curve_from_control_points({{0, 0}, {1, 0}, {1, 1}, {1, 2}, {1, 2}}, 3);
  ASSERT_LT(c.derivatives(1.0, 1)[1].norm(), c.vanishing_speed());
  // The curve approaches (1,2) going +y, so the heading is +pi/2 at the end and just before.
  EXPECT_NEAR(c.heading(1.0), std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(c.heading(1.0 - 1e-7), std::numbers::pi / 2, 1e-4);
  EXPECT_TRUE(std::isfinite(c.curvature(1.0)));
  EXPECT_TRUE(std::isfinite(c.heading_rate(1.0)));
  // heading_rate tends to its limit continuously.
  EXPECT_NEAR(c.heading_rate(1.0), c.heading_rate(1.0 - 1e-6), 1e-3);
}

// The same at a repeated start point: just after it the curve leaves along +C'' (the
// approaching rule's -C'' would point backwards).
TEST(NurbsCurve, HeadingJustAfterARepeatedStartPointFollowsTheTravelDirection) {
  const NurbsCurve c = curve_from_control_points({{0, 0}, {0, 0}, {1, 0}, {1, 1}}, 2);
  ASSERT_LT(c.derivatives(0.0, 1)[1].norm(), c.vanishing_speed());
  EXPECT_NEAR(c.heading(0.0), 0.0, 1e-9);
  for (double u : {1e-12, 1e-10, 1e-6}) {
    EXPECT_NEAR(c.heading(u), 0.0, 1e-4) << "u=" << u;  // +x, towards P2
  }
}

}  // namespace
}  // namespace ddmr::trajectory
