#include "ddmr/trajectory/paper_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ddmr/trajectory/curve_builder.hpp"
#include "ddmr/trajectory/curve_error.hpp"
#include "table_one.hpp"

namespace ddmr::trajectory {
namespace {

NurbsCurve quarter_circle(bool clockwise) {
  if (clockwise) {
    return NurbsCurve::create(2, {{0, 1}, {1, 1}, {1, 0}}, {2, 1, 1}, {0, 0, 0, 1, 1, 1});
  }
  return NurbsCurve::create(2, {{1, 0}, {1, 1}, {0, 1}}, {1, 1, 2}, {0, 0, 0, 1, 1, 1});
}

TEST(PaperProfile, QuarterCircleClosedForm) {
  // |C'(u)| = 2 / (1 + u^2) peaks at 2 (u = 0), so T = 2 / v_max; u = t / T.
  const double v_max = 0.5;
  const ReferenceTable table = make_paper_profile(quarter_circle(false), v_max, 0.001);
  EXPECT_NEAR(table.duration_s(), 4.0, 1e-3);
  const double duration = 2.0 / v_max;
  for (double t = 0.0; t <= 4.0; t += 0.25) {
    const ReferenceSample s = table.sample(t);
    const double u = std::min(t / duration, 1.0);
    const double v = 2.0 / (1.0 + u * u) / duration;
    EXPECT_NEAR(s.x_m, (1 - u * u) / (1 + u * u), 1e-9) << "t=" << t;
    EXPECT_NEAR(s.y_m, 2 * u / (1 + u * u), 1e-9);
    if (t < table.duration_s()) {
      EXPECT_NEAR(s.v_m_s, v, 1e-9);
      EXPECT_NEAR(s.omega_rad_s, v, 1e-9);  // unit radius, turning left: omega = +v
    }
    EXPECT_NEAR(s.s_m, 2 * std::atan(u), 1e-9);
  }
  EXPECT_NEAR(table.sample(0.0).v_m_s, v_max, 1e-12);
}

TEST(PaperProfile, OmegaKeepsTheSignOfTheTurn) {
  // The paper's theta_d = V/rho with rho = |...| would be positive here; a right turn has
  // omega < 0.
  const ReferenceTable table = make_paper_profile(quarter_circle(true), 0.3, 0.001);
  EXPECT_LT(table.sample(1.0).omega_rad_s, 0.0);
  EXPECT_NEAR(table.sample(1.0).omega_rad_s, -table.sample(1.0).v_m_s, 1e-9);
}

TEST(PaperProfile, TableIPeaksAtVmax) {
  const NurbsCurve c = curve_from_control_points(test::table_one(), 3);
  const ReferenceTable table = make_paper_profile(c, 0.3, 0.001);
  double v_peak = 0.0;
  double omega_min = 0.0;
  double omega_max = 0.0;
  for (const auto& s : table.samples()) {
    v_peak = std::max(v_peak, s.v_m_s);
    omega_min = std::min(omega_min, s.omega_rad_s);
    omega_max = std::max(omega_max, s.omega_rad_s);
    ASSERT_TRUE(std::isfinite(s.omega_rad_s) && std::isfinite(s.theta_rad));
  }
  EXPECT_NEAR(v_peak, 0.3, 1e-6);
  EXPECT_LT(omega_min, -0.1);  // the curve turns both ways
  EXPECT_GT(omega_max, 0.1);
  EXPECT_NEAR(table.samples().back().v_m_s, 0.0, 1e-9);  // A13 = A14: C'(1) = 0
  EXPECT_NEAR(table.samples().back().x_m, -0.6, 1e-12);
  EXPECT_NEAR(table.samples().back().y_m, 0.0, 1e-12);
}

TEST(PaperProfile, RejectsBadSpeed) {
  EXPECT_THROW((void)make_paper_profile(quarter_circle(false), 0.0, 0.001), CurveError);
  EXPECT_THROW((void)make_paper_profile(quarter_circle(false), 0.3, 0.0), CurveError);
}

}  // namespace
}  // namespace ddmr::trajectory
