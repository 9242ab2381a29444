#include "ddmr/kinematics/tracking_error.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace ddmr::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(TrackingError, RotatesIntoTheRobotFrame) {
  // Robot at the origin facing +y; the reference 1 m along +x is to its right.
  const TrackingError e = tracking_error({1, 0, 0}, {0, 0, kPi / 2});
  EXPECT_NEAR(e.x_m, 0.0, 1e-15);
  EXPECT_NEAR(e.y_m, -1.0, 1e-15);
  EXPECT_NEAR(e.theta_rad, -kPi / 2, 1e-15);
  EXPECT_NEAR(e.distance_m(), 1.0, 1e-15);
}

TEST(TrackingError, WrapsTheHeadingError) {
  EXPECT_NEAR(tracking_error({0, 0, kPi - 0.1}, {0, 0, -kPi + 0.1}).theta_rad, -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);  // (-pi, pi]
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.5), -kPi + 0.5, 1e-12);
}

}  // namespace
}  // namespace ddmr::kinematics
