#include "ddmr/trajectory/tangent_break.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ddmr/trajectory/curve_builder.hpp"
#include "table_one.hpp"

namespace ddmr::trajectory {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(TangentBreak, EveryCornerOfADegreeOneSquare) {
  const NurbsCurve square = curve_from_control_points({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}, 1);
  const std::vector<TangentBreak> breaks = find_tangent_breaks(square);
  ASSERT_EQ(breaks.size(), 3u);
  const Eigen::Vector2d corners[3] = {{1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(breaks[i].u, 0.25 * (i + 1), 1e-15);
    EXPECT_LT((breaks[i].point_m - corners[i]).norm(), 1e-15);
    EXPECT_NEAR(breaks[i].turn_rad, kPi / 2, 1e-12);  // left turns
    EXPECT_NEAR(breaks[i].heading_in_rad, i * kPi / 2, 1e-12);
    EXPECT_FALSE(breaks[i].stalls_in || breaks[i].stalls_out);
  }
  EXPECT_EQ(describe(breaks[0]), "(1.000, 0.000) m, u = 0.25, turn 90.0 deg left");
}

TEST(TangentBreak, ACubicCornerAtAKnotOfMultiplicityThree) {
  // The curve passes through P3 = (3, 0) at u = 0.5, arriving along +x and leaving along +y.
  const NurbsCurve c =
      NurbsCurve::create(3, {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}, {3, 3}},
                         std::vector<double>(7, 1.0), {0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1, 1});
  const std::vector<TangentBreak> breaks = find_tangent_breaks(c);
  ASSERT_EQ(breaks.size(), 1u);
  EXPECT_EQ(breaks[0].u, 0.5);
  EXPECT_LT((breaks[0].point_m - Eigen::Vector2d(3, 0)).norm(), 1e-14);
  EXPECT_NEAR(breaks[0].turn_rad, kPi / 2, 1e-12);
}

TEST(TangentBreak, ARepeatedControlPointWhereCPrimeVanishes) {
  // Degree 2, P1 = P2, knots {0,0,0,1/2,1,1,1}: C'(1/2) = 2 (P2 - P1) / (1/2) = 0. Arriving
  // along P1 - P0 = +x, leaving along P3 - P2 = +y.
  const NurbsCurve c = curve_from_control_points({{0, 0}, {1, 0}, {1, 0}, {1, 1}}, 2);
  const std::vector<TangentBreak> breaks = find_tangent_breaks(c);
  ASSERT_EQ(breaks.size(), 1u);
  EXPECT_EQ(breaks[0].u, 0.5);
  EXPECT_LT((breaks[0].point_m - Eigen::Vector2d(1, 0)).norm(), 1e-14);
  EXPECT_NEAR(breaks[0].heading_in_rad, 0.0, 1e-12);
  EXPECT_NEAR(breaks[0].heading_out_rad, kPi / 2, 1e-12);
  EXPECT_TRUE(breaks[0].stalls_in && breaks[0].stalls_out);
  EXPECT_NE(describe(breaks[0]).find("C' vanishes"), std::string::npos);
}

TEST(TangentBreak, ACuspInsideASpan) {
  // The cubic Bezier (0,0), (1,1), (0,1), (1,0): C'(t) = 3 ((1 - 2t)^2, 1 - 2t) vanishes at
  // t = 1/2, C(1/2) = (1/2, 3/4), and the direction of travel reverses there.
  const NurbsCurve c = curve_from_control_points({{0, 0}, {1, 1}, {0, 1}, {1, 0}}, 3);
  const std::vector<TangentBreak> breaks = find_tangent_breaks(c);
  ASSERT_EQ(breaks.size(), 1u);
  EXPECT_NEAR(breaks[0].u, 0.5, 1e-9);
  EXPECT_LT((breaks[0].point_m - Eigen::Vector2d(0.5, 0.75)).norm(), 1e-9);
  EXPECT_NEAR(std::abs(breaks[0].turn_rad), kPi, 1e-12);
  EXPECT_NEAR(
      std::abs(std::remainder(breaks[0].heading_out_rad - breaks[0].heading_in_rad, 2 * kPi)), kPi,
      1e-6);
  EXPECT_TRUE(breaks[0].stalls_in && breaks[0].stalls_out);
}

TEST(TangentBreak, NoneOnSmoothCurves) {
  const NurbsCurve table_one = curve_from_control_points(test::table_one(), 3);
  EXPECT_TRUE(find_tangent_breaks(table_one).empty());
  // A13 = A14: C' vanishes at the end, which is a stop anyway and not a break.
  const auto spans = curve_spans(table_one);
  EXPECT_FALSE(stalls_at_start(spans));
  EXPECT_TRUE(stalls_at_end(spans));
  // A straight polygon has knots but no corner.
  EXPECT_TRUE(find_tangent_breaks(curve_from_control_points({{0, 0}, {1, 0}, {3, 0}}, 1)).empty());
  const NurbsCurve circle =
      NurbsCurve::create(2, {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}},
                         {1, std::sqrt(0.5), 1, std::sqrt(0.5), 1}, {0, 0, 0, 0.5, 0.5, 1, 1, 1});
  EXPECT_TRUE(find_tangent_breaks(circle).empty());  // C0 knot, C1 geometry
}

TEST(TangentBreak, AReversalOnAPolygon) {
  const std::vector<TangentBreak> breaks =
      find_tangent_breaks(curve_from_control_points({{0, 0}, {1, 0}, {0, 0}}, 1));
  ASSERT_EQ(breaks.size(), 1u);
  EXPECT_NEAR(std::abs(breaks[0].turn_rad), kPi, 1e-12);
}

}  // namespace
}  // namespace ddmr::trajectory
