#include "ddmr/trajectory/arc_length.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ddmr/trajectory/curve_builder.hpp"

namespace ddmr::trajectory {
namespace {

NurbsCurve quarter_circle() {
  return NurbsCurve::create(2, {{1, 0}, {1, 1}, {0, 1}}, {1, 1, 2}, {0, 0, 0, 1, 1, 1});
}

TEST(ArcLength, QuarterCircleIsPiOverTwo) {
  const ArcLength arc(quarter_circle());
  EXPECT_NEAR(arc.total_m(), std::numbers::pi / 2, 1e-12);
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
  for (double s = 0.0; s <= std::numbers::pi / 2; s += 0.01) {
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

}  // namespace
}  // namespace ddmr::trajectory
