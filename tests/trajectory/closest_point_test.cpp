#include "ddmr/trajectory/closest_point.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ddmr::trajectory {
namespace {

TEST(ClosestPoint, ProjectsRadiallyOntoTheQuarterCircle) {
  const NurbsCurve c =
      NurbsCurve::create(2, {{1, 0}, {1, 1}, {0, 1}}, {1, 1, 2}, {0, 0, 0, 1, 1, 1});
  for (double angle = 0.1; angle < 1.5; angle += 0.2) {
    for (double radius : {0.5, 1.0, 1.7}) {
      const Eigen::Vector2d p(radius * std::cos(angle), radius * std::sin(angle));
      const Projection proj = closest_point(c, p);
      EXPECT_NEAR(proj.distance_m, std::abs(radius - 1.0), 1e-12);
      EXPECT_NEAR(proj.u, std::tan(angle / 2), 1e-10);  // u = tan(angle / 2)
    }
  }
  // Beyond the end: the end point.
  const Projection end = closest_point(c, {-1.0, 2.0});
  EXPECT_NEAR(end.u, 1.0, 1e-12);
  EXPECT_NEAR(end.distance_m, std::hypot(1.0, 1.0), 1e-12);
}

}  // namespace
}  // namespace ddmr::trajectory
