#include "ddmr/kinematics/robot_description.hpp"

#include <gtest/gtest.h>

namespace ddmr::kinematics {
namespace {

TEST(RobotDescription, ControlGeometryIsTheBuiltOneUntilCalibrated) {
  RobotDescription robot;
  EXPECT_EQ(&robot.control_geometry(), &robot.geometry);
  EXPECT_DOUBLE_EQ(robot.control_geometry().left_radius_m(), 0.0475);
  EXPECT_DOUBLE_EQ(robot.control_geometry().wheel_separation_m, 0.3);
}

TEST(RobotDescription, CalibratedGeometryLeavesTheBuiltOneAlone) {
  RobotDescription robot;
  DiffDriveGeometry measured = robot.geometry;
  measured.wheel_radius_left_m = 0.048925;
  measured.wheel_radius_right_m = 0.0475;
  measured.wheel_separation_m = 0.294;
  robot.calibrated = measured;
  EXPECT_DOUBLE_EQ(robot.control_geometry().left_radius_m(), 0.048925);
  EXPECT_DOUBLE_EQ(robot.control_geometry().wheel_separation_m, 0.294);
  // The robot as built (the simulated plants' basis) is unchanged.
  EXPECT_DOUBLE_EQ(robot.geometry.left_radius_m(), 0.0475);
  EXPECT_DOUBLE_EQ(robot.geometry.wheel_separation_m, 0.3);
}

}  // namespace
}  // namespace ddmr::kinematics
