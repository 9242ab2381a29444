#include "ddmr/plant/realistic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ddmr::plant {
namespace {

RealisticPlantParams quiet() {
  RealisticPlantParams p;
  p.imu_yaw_noise_rad = 0.0;
  p.imu_yaw_drift_rad_s = 0.0;
  p.imu_yaw_rate_noise_rad_s = 0.0;
  return p;
}

// The paper's robot with a practically unlimited wheel acceleration.
kinematics::RobotDescription robot(double speed_max = 10.0, double accel_max = 1e6) {
  return {{0.0475, 0.3}, speed_max, accel_max, 28000.0};
}

TEST(RealisticPlant, MotorIsFirstOrderBehindOnePeriodOfLatency) {
  RealisticPlantParams p = quiet();
  p.motor_time_constant_s = 0.05;
  p.command_latency_steps = 1;
  RealisticPlant plant(robot(), p);
  const double dt = 0.01;
  plant.step({2.0, 2.0}, dt);  // applies the previous (zero) command
  EXPECT_DOUBLE_EQ(plant.wheel_speeds().left_rad_s, 0.0);
  for (int i = 0; i < 5; ++i) {
    plant.step({2.0, 2.0}, dt);
  }
  // 5 periods = 50 ms = one time constant of the new command.
  EXPECT_NEAR(plant.wheel_speeds().left_rad_s, 2.0 * (1.0 - std::exp(-1.0)), 1e-9);
}

TEST(RealisticPlant, SaturatesWheelSpeedAndAcceleration) {
  RealisticPlantParams p = quiet();
  p.command_latency_steps = 0;
  p.motor_time_constant_s = 0.0;
  RealisticPlant plant(robot(5.0, 10.0), p);
  plant.step({100.0, -100.0}, 0.1);
  EXPECT_NEAR(plant.wheel_speeds().left_rad_s, 1.0, 1e-12);  // 10 rad/s^2 for 0.1 s
  for (int i = 0; i < 20; ++i) {
    plant.step({100.0, -100.0}, 0.1);
  }
  EXPECT_DOUBLE_EQ(plant.wheel_speeds().left_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(plant.wheel_speeds().right_rad_s, -5.0);
}

TEST(RealisticPlant, EncoderCountsOneRevolution) {
  RealisticPlantParams p = quiet();
  p.command_latency_steps = 0;
  p.motor_time_constant_s = 0.0;
  RealisticPlant plant(robot(), p);
  // 2 pi rad/s for 1 s on the left wheel only: 28 000 counts (500 x 4 x 14).
  for (int i = 0; i < 100; ++i) {
    plant.step({2.0 * std::numbers::pi, 0.0}, 0.01);
  }
  EXPECT_NEAR(static_cast<double>(plant.read_sensors().left_counts), 28000.0, 1.0);
  EXPECT_EQ(plant.read_sensors().right_counts, 0);
  // The left wheel drove 2 pi r forward, half of it at the centre, turning right.
  EXPECT_NEAR(plant.true_pose().theta_rad, -2.0 * std::numbers::pi * 0.0475 / 0.3, 1e-6);
}

TEST(RealisticPlant, SameSeedSameRunOtherSeedOtherNoise) {
  RealisticPlantParams p;
  p.slip_std = 0.05;
  RealisticPlant a(robot(), p);
  RealisticPlant b(robot(), p);
  p.seed = 2;
  RealisticPlant c(robot(), p);
  for (int i = 0; i < 200; ++i) {
    a.step({3.0, 4.0}, 0.01);
    b.step({3.0, 4.0}, 0.01);
    c.step({3.0, 4.0}, 0.01);
  }
  EXPECT_EQ(a.true_pose().x_m, b.true_pose().x_m);
  EXPECT_EQ(a.read_sensors().imu_yaw_rad, b.read_sensors().imu_yaw_rad);
  EXPECT_NE(a.true_pose().x_m, c.true_pose().x_m);
}

TEST(RealisticPlant, APushMovesTheRobotSidewaysUnseenByTheEncoders) {
  RealisticPlantParams p = quiet();
  p.push_at_s = 0.05;
  p.push_lateral_m = 0.1;
  p.push_turn_rad = 0.2;
  RealisticPlant plant(robot(), p);
  plant.reset({1.0, 2.0, std::numbers::pi / 2});  // facing +y: its left is -x
  for (int k = 0; k < 4; ++k) {
    plant.step({0.0, 0.0}, 0.01);
  }
  EXPECT_DOUBLE_EQ(plant.true_pose().x_m, 1.0);  // not yet
  plant.step({0.0, 0.0}, 0.01);
  EXPECT_NEAR(plant.true_pose().x_m, 0.9, 1e-12);
  EXPECT_NEAR(plant.true_pose().y_m, 2.0, 1e-12);
  EXPECT_NEAR(plant.true_pose().theta_rad, std::numbers::pi / 2 + 0.2, 1e-12);
  EXPECT_EQ(plant.read_sensors().left_counts, 0);
  EXPECT_EQ(plant.read_sensors().right_counts, 0);
  EXPECT_NEAR(plant.read_sensors().imu_yaw_rad, std::numbers::pi / 2 + 0.2, 1e-9);
  plant.step({0.0, 0.0}, 0.01);  // once only
  EXPECT_NEAR(plant.true_pose().x_m, 0.9, 1e-12);
}

TEST(RealisticPlant, RejectsBadParameters) {
  RealisticPlantParams p;
  p.command_latency_steps = 9;
  EXPECT_THROW(RealisticPlant(robot(), p), std::invalid_argument);
}

}  // namespace
}  // namespace ddmr::plant
