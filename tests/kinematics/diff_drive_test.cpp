#include "ddmr/kinematics/diff_drive.hpp"

#include <gtest/gtest.h>

namespace ddmr::kinematics {
namespace {

const DiffDriveGeometry kPaperRobot{0.0475, 0.3};

TEST(DiffDrive, ForwardKinematicsIsEquationOne) {
  // V = r (w2 + w1) / 2 = 0.0475 * 11; theta-dot = r (w2 - w1) / (2 l) = 0.0475 * 2 / 0.3.
  const Twist t = forward_kinematics(kPaperRobot, {10.0, 12.0});
  EXPECT_DOUBLE_EQ(t.v_m_s, 0.0475 * 11.0);
  EXPECT_DOUBLE_EQ(t.omega_rad_s, 0.0475 * 2.0 / 0.3);
}

TEST(DiffDrive, InverseUndoesForward) {
  const WheelSpeeds w = inverse_kinematics(kPaperRobot, {0.3, -0.7});
  EXPECT_NEAR(w.left_rad_s, (0.3 + 0.15 * 0.7) / 0.0475, 1e-12);
  EXPECT_NEAR(w.right_rad_s, (0.3 - 0.15 * 0.7) / 0.0475, 1e-12);
  const Twist back = forward_kinematics(kPaperRobot, w);
  EXPECT_NEAR(back.v_m_s, 0.3, 1e-12);
  EXPECT_NEAR(back.omega_rad_s, -0.7, 1e-12);
}

TEST(DiffDrive, SaturationKeepsTheCurvature) {
  WheelSpeeds w{4.0, -12.0};
  EXPECT_TRUE(saturate_wheel_speeds(w, 6.0));
  EXPECT_DOUBLE_EQ(w.left_rad_s, 2.0);
  EXPECT_DOUBLE_EQ(w.right_rad_s, -6.0);
  WheelSpeeds ok{1.0, 2.0};
  EXPECT_FALSE(saturate_wheel_speeds(ok, 6.0));
  EXPECT_DOUBLE_EQ(ok.right_rad_s, 2.0);
}

}  // namespace
}  // namespace ddmr::kinematics
