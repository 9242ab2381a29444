#include "ddmr/trajectory/turn_in_place.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {
namespace {

TEST(TurnInPlace, TrapezoidWhenTheTurnReachesOmegaMax) {
  // pi/2 at omega <= 2, alpha = 10/3: the ramps turn omega^2/alpha = 1.2 rad < pi/2, so it
  // cruises: T = angle/omega + omega/alpha = pi/4 + 0.6.
  const double alpha = 10.0 / 3.0;
  const TurnInPlace turn(std::numbers::pi / 2, 2.0, alpha);
  EXPECT_NEAR(turn.duration_s(), std::numbers::pi / 4 + 0.6, 1e-12);
  EXPECT_NEAR(turn.angle_at(0.6), 0.5 * alpha * 0.36, 1e-12);  // end of the ramp
  EXPECT_NEAR(turn.rate_at(0.6), 2.0, 1e-12);
  EXPECT_NEAR(turn.rate_at(0.3), alpha * 0.3, 1e-12);
  EXPECT_NEAR(turn.angle_at(turn.duration_s()), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(turn.angle_at(0.5 * turn.duration_s()), std::numbers::pi / 4, 1e-12);
  EXPECT_EQ(turn.angle_at(-1.0), 0.0);
  EXPECT_EQ(turn.rate_at(-1.0), 0.0);
  EXPECT_EQ(turn.rate_at(turn.duration_s() + 1.0), 0.0);
  // The rate is the derivative of the angle and never exceeds its limits.
  const double h = 1e-6;
  for (double t = h; t < turn.duration_s() - h; t += 0.01) {
    EXPECT_NEAR((turn.angle_at(t + h) - turn.angle_at(t - h)) / (2 * h), turn.rate_at(t), 1e-5);
    EXPECT_LE(turn.rate_at(t), 2.0);
  }
}

TEST(TurnInPlace, TriangleWhenShortAndMirroredForRightTurns) {
  // 0.1 rad at alpha = 1: peak sqrt(0.1) < omega_max, T = 2 sqrt(0.1).
  const TurnInPlace turn(-0.1, 2.0, 1.0);
  EXPECT_NEAR(turn.duration_s(), 2 * std::sqrt(0.1), 1e-12);
  EXPECT_NEAR(turn.angle_at(0.5 * turn.duration_s()), -0.05, 1e-12);
  EXPECT_NEAR(turn.rate_at(0.5 * turn.duration_s()), -std::sqrt(0.1), 1e-12);
  EXPECT_NEAR(turn.angle_rad(), -0.1, 1e-15);
  EXPECT_EQ(TurnInPlace(0.0, 2.0, 1.0).duration_s(), 0.0);
}

TEST(TurnInPlace, RejectsBadLimits) {
  EXPECT_THROW(TurnInPlace(1.0, 0.0, 1.0), CurveError);
  EXPECT_THROW(TurnInPlace(1.0, 1.0, -1.0), CurveError);
  EXPECT_THROW(TurnInPlace(NAN, 1.0, 1.0), CurveError);
}

}  // namespace
}  // namespace ddmr::trajectory
