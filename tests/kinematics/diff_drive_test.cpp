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

TEST(DiffDrive, EqualRadiiGiveThePapersProductsBitForBit) {
  // The expressions ddmr evaluated before wheels had radii of their own, literally: an
  // uncalibrated robot (and the paper's results) must not move by one bit.
  DiffDriveGeometry per_wheel = kPaperRobot;
  per_wheel.wheel_radius_left_m = 0.0475;
  per_wheel.wheel_radius_right_m = 0.0475;
  const double r = 0.0475;
  const double b = 0.3;
  for (const WheelSpeeds w : {WheelSpeeds{10.0, 12.0}, WheelSpeeds{-3.3, 7.1},
                              WheelSpeeds{0.123456789, 0.987654321}, WheelSpeeds{-9.9, -1e-3}}) {
    for (const DiffDriveGeometry& g : {kPaperRobot, per_wheel}) {
      const Twist t = forward_kinematics(g, w);
      EXPECT_EQ(t.v_m_s, r * 0.5 * (w.right_rad_s + w.left_rad_s));
      EXPECT_EQ(t.omega_rad_s, r * (w.right_rad_s - w.left_rad_s) / b);
    }
  }
  for (const Twist t : {Twist{0.3, -0.7}, Twist{0.123, 1.9}, Twist{-0.05, 0.0}}) {
    const WheelSpeeds w = inverse_kinematics(per_wheel, t);
    EXPECT_EQ(w.left_rad_s, (t.v_m_s - 0.5 * b * t.omega_rad_s) / r);
    EXPECT_EQ(w.right_rad_s, (t.v_m_s + 0.5 * b * t.omega_rad_s) / r);
  }
}

TEST(DiffDrive, EachWheelItsOwnRadius) {
  // r_L = 0.05, r_R = 0.045, 2l = 0.32; w1 = 10, w2 = 12 rad/s: the wheels' ground speeds
  // are 0.5 and 0.54 m/s, so V = 0.52 m/s and theta-dot = 0.04 / 0.32 = 0.125 rad/s.
  DiffDriveGeometry g{0.0475, 0.32};
  g.wheel_radius_left_m = 0.05;
  g.wheel_radius_right_m = 0.045;
  EXPECT_DOUBLE_EQ(g.left_radius_m(), 0.05);
  EXPECT_DOUBLE_EQ(g.right_radius_m(), 0.045);
  const Twist t = forward_kinematics(g, {10.0, 12.0});
  EXPECT_NEAR(t.v_m_s, 0.52, 1e-15);
  EXPECT_NEAR(t.omega_rad_s, 0.125, 1e-15);
  // Inverse: w1 = (V - l theta-dot) / r_L = (0.52 - 0.02) / 0.05, w2 = (0.52 + 0.02) / 0.045.
  const WheelSpeeds w = inverse_kinematics(g, {0.52, 0.125});
  EXPECT_NEAR(w.left_rad_s, 10.0, 1e-12);
  EXPECT_NEAR(w.right_rad_s, 12.0, 1e-12);
}

TEST(DiffDrive, OneWheelGivenKeepsTheOtherAtTheCommonRadius) {
  DiffDriveGeometry g{0.0475, 0.3};
  g.wheel_radius_right_m = 0.05;
  EXPECT_DOUBLE_EQ(g.left_radius_m(), 0.0475);
  // Equal wheel speeds no longer drive straight: the bigger right wheel turns it left.
  const Twist t = forward_kinematics(g, {10.0, 10.0});
  EXPECT_NEAR(t.v_m_s, 0.5 * (0.5 + 0.475), 1e-15);
  EXPECT_NEAR(t.omega_rad_s, (0.5 - 0.475) / 0.3, 1e-15);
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
