#include "ddmr/calibration/true_geometry.hpp"

#include <gtest/gtest.h>

#include "ddmr/kinematics/unicycle.hpp"
#include "ddmr/scenario/scenario_builder.hpp"

namespace ddmr::calibration {
namespace {

/// A realistic plant without lag, latency or noise, whose wheels are the scaled ones.
scenario::Scenario scaled_robot() {
  scenario::Scenario s;
  s.plant = scenario::PlantKind::kRealistic;
  s.robot.wheel_accel_max_rad_s2 = 1e9;
  s.realistic.motor_time_constant_s = 0.0;
  s.realistic.command_latency_steps = 0;
  s.realistic.imu_yaw_noise_rad = 0.0;
  s.realistic.imu_yaw_drift_rad_s = 0.0;
  s.realistic.imu_yaw_rate_noise_rad_s = 0.0;
  s.realistic.wheel_radius_scale_left = 1.03;
  s.realistic.wheel_radius_scale_right = 0.99;
  s.realistic.wheel_separation_scale = 0.98;
  return s;
}

kinematics::Pose2 drive(const scenario::Scenario& s, const kinematics::WheelSpeeds& w) {
  const auto plant = scenario::make_plant(s);
  plant->reset({});
  for (int i = 0; i < 100; ++i) {
    plant->step(w, 0.01);
  }
  return plant->true_pose();
}

TEST(TrueGeometry, IsHowTheSimulatedPlantMoves) {
  const scenario::Scenario s = scaled_robot();
  const kinematics::DiffDriveGeometry g = true_geometry(s);
  EXPECT_DOUBLE_EQ(*g.wheel_radius_left_m, 0.0475 * 1.03);
  EXPECT_DOUBLE_EQ(*g.wheel_radius_right_m, 0.0475 * 0.99);
  EXPECT_DOUBLE_EQ(g.wheel_separation_m, 0.3 * 0.98);
  // One second at constant wheel speeds: the arc of eq. 1 with the true geometry.
  for (const kinematics::WheelSpeeds w :
       {kinematics::WheelSpeeds{3.0, 5.0}, kinematics::WheelSpeeds{-4.0, 4.0}}) {
    const kinematics::Twist twist{
        0.5 * (*g.wheel_radius_left_m * w.left_rad_s + *g.wheel_radius_right_m * w.right_rad_s),
        (*g.wheel_radius_right_m * w.right_rad_s - *g.wheel_radius_left_m * w.left_rad_s) /
            g.wheel_separation_m};
    const kinematics::Pose2 expected = kinematics::integrate_arc({}, twist, 1.0);
    const kinematics::Pose2 moved = drive(s, w);
    EXPECT_NEAR(moved.x_m, expected.x_m, 1e-9);
    EXPECT_NEAR(moved.y_m, expected.y_m, 1e-9);
    EXPECT_NEAR(moved.theta_rad, expected.theta_rad, 1e-9);
  }
}

TEST(TrueGeometry, CalibrationDoesNotChangeTheSimulatedRobot) {
  const scenario::Scenario before = scaled_robot();
  scenario::Scenario after = before;
  kinematics::DiffDriveGeometry measured = true_geometry(before);
  after.robot.calibrated = measured;  // what a perfect calibration would write
  const kinematics::DiffDriveGeometry a = true_geometry(before);
  const kinematics::DiffDriveGeometry b = true_geometry(after);
  EXPECT_EQ(*a.wheel_radius_left_m, *b.wheel_radius_left_m);
  EXPECT_EQ(*a.wheel_radius_right_m, *b.wheel_radius_right_m);
  EXPECT_EQ(a.wheel_separation_m, b.wheel_separation_m);
  // And the plant moves the same, bit for bit, under the same commands.
  const kinematics::Pose2 p = drive(before, {3.0, 5.0});
  const kinematics::Pose2 q = drive(after, {3.0, 5.0});
  EXPECT_EQ(p.x_m, q.x_m);
  EXPECT_EQ(p.y_m, q.y_m);
  EXPECT_EQ(p.theta_rad, q.theta_rad);
  // The ideal plant is the robot as built.
  after.plant = scenario::PlantKind::kIdeal;
  EXPECT_DOUBLE_EQ(*true_geometry(after).wheel_radius_left_m, 0.0475);
  EXPECT_DOUBLE_EQ(true_geometry(after).wheel_separation_m, 0.3);
}

}  // namespace
}  // namespace ddmr::calibration
