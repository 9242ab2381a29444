#include "ddmr/kinematics/unicycle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ddmr::kinematics {
namespace {

TEST(Unicycle, OneStepIsTheExactArc) {
  // Constant v, omega from the origin: x = R sin(wt), y = R (1 - cos(wt)), R = v / w.
  const Twist tw{0.3, 1.2};
  const double t = 0.9;
  const Pose2 p = integrate_arc({}, tw, t);
  const double r = tw.v_m_s / tw.omega_rad_s;
  EXPECT_NEAR(p.x_m, r * std::sin(1.2 * t), 1e-15);
  EXPECT_NEAR(p.y_m, r * (1 - std::cos(1.2 * t)), 1e-15);
  EXPECT_NEAR(p.theta_rad, 1.2 * t, 1e-15);
}

TEST(Unicycle, ManyStepsCloseTheCircle) {
  Pose2 p{1.0, 2.0, 0.5};
  const Twist tw{0.5, 2 * std::numbers::pi / 10.0};  // one turn in 10 s
  for (int i = 0; i < 10000; ++i) {
    p = integrate_arc(p, tw, 0.001);
  }
  EXPECT_NEAR(p.x_m, 1.0, 1e-11);
  EXPECT_NEAR(p.y_m, 2.0, 1e-11);
  EXPECT_NEAR(p.theta_rad, 0.5, 1e-11);
}

TEST(Unicycle, StraightLineAndTurnInPlace) {
  const Pose2 line = integrate_arc({0, 0, std::numbers::pi / 2}, {2.0, 0.0}, 0.5);
  EXPECT_NEAR(line.x_m, 0.0, 1e-15);
  EXPECT_NEAR(line.y_m, 1.0, 1e-15);
  const Pose2 spin = integrate_arc({1, 1, 0}, {0.0, 1.0}, 1.0);
  EXPECT_DOUBLE_EQ(spin.x_m, 1.0);
  EXPECT_DOUBLE_EQ(spin.theta_rad, 1.0);
}

}  // namespace
}  // namespace ddmr::kinematics
