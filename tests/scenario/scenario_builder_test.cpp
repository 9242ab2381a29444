#include "ddmr/scenario/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ddmr::scenario {
namespace {

TrajectoryConfig s_bend(TrajectoryConfig::Mode mode) {
  TrajectoryConfig t;
  t.mode = mode;
  t.points = {{0, 0}, {0.3, 0}, {0.5, 0.2}, {0.7, 0.2}, {1.0, 0.2}};
  return t;
}

TEST(ScenarioBuilder, OffsetTranslatesTheWholeCurveInBothModes) {
  for (const auto mode :
       {TrajectoryConfig::Mode::kControlPoints, TrajectoryConfig::Mode::kInterpolate}) {
    std::vector<std::string> warnings;
    TrajectoryConfig moved = s_bend(mode);
    moved.offset_m = {3.0, -4.0};
    const trajectory::NurbsCurve a = build_curve(s_bend(mode), warnings);
    const trajectory::NurbsCurve b = build_curve(moved, warnings);
    // The path starts at the first point moved by the offset (both modes pass through it).
    EXPECT_NEAR(b.point(0.0).x(), 3.0, 1e-12);
    EXPECT_NEAR(b.point(0.0).y(), -4.0, 1e-12);
    for (double u = 0.0; u <= 1.0; u += 0.05) {
      EXPECT_NEAR(b.point(u).x() - a.point(u).x(), 3.0, 1e-12) << u;
      EXPECT_NEAR(b.point(u).y() - a.point(u).y(), -4.0, 1e-12) << u;
      // Same shape: the tangent is unchanged.
      EXPECT_NEAR((b.derivatives(u, 1)[1] - a.derivatives(u, 1)[1]).norm(), 0.0, 1e-9) << u;
    }
  }
}

}  // namespace
}  // namespace ddmr::scenario
