#include "ddmr/estimation/odometry_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ddmr/plant/ideal_plant.hpp"

namespace ddmr::estimation {
namespace {

constexpr double kCounts = 28000.0;
const kinematics::RobotDescription kRobot{{0.0475, 0.3}, 10.0, 40.0, kCounts};

EstimatorInput counts(double t, double left_rev, double right_rev, double yaw = 0.0) {
  return {t, std::llround(left_rev * kCounts), std::llround(right_rev * kCounts), yaw, true};
}

TEST(OdometryEstimator, StraightLineFromCounts) {
  OdometryEstimator est(kRobot, {-1.0});
  est.reset({1.0, 2.0, std::numbers::pi / 2}, counts(0.0, 0, 0));
  const EstimatedState& s = est.update(counts(1.0, 1.0, 1.0));
  // One revolution of both wheels: 2 pi r forward along +y.
  EXPECT_NEAR(s.pose.x_m, 1.0, 1e-12);
  EXPECT_NEAR(s.pose.y_m, 2.0 + 2 * std::numbers::pi * 0.0475, 1e-12);
  EXPECT_NEAR(s.twist.v_m_s, 2 * std::numbers::pi * 0.0475, 1e-12);
  EXPECT_NEAR(s.wheel_speeds.left_rad_s, 2 * std::numbers::pi, 1e-12);
}

TEST(OdometryEstimator, TurnInPlace) {
  OdometryEstimator est(kRobot, {-1.0});
  est.reset({}, counts(0.0, 0, 0));
  // Wheels opposite by a quarter revolution each: turn = r (dR - dL) / 2l.
  const EstimatedState& s = est.update(counts(1.0, -0.25, 0.25));
  EXPECT_NEAR(s.pose.theta_rad, 0.0475 * std::numbers::pi / 0.3, 1e-12);
  EXPECT_NEAR(std::hypot(s.pose.x_m, s.pose.y_m), 0.0, 1e-12);
}

TEST(OdometryEstimator, EachWheelItsOwnRadius) {
  // The calibrated geometry, not the one as built: r_L = 0.05, r_R = 0.045, 2l = 0.32.
  kinematics::RobotDescription robot = kRobot;
  kinematics::DiffDriveGeometry measured{0.0475, 0.32};
  measured.wheel_radius_left_m = 0.05;
  measured.wheel_radius_right_m = 0.045;
  robot.calibrated = measured;
  OdometryEstimator est(robot, {-1.0});
  est.reset({}, counts(0.0, 0, 0));
  // One revolution of each wheel: the wheels roll 2 pi r_L and 2 pi r_R, so the centre
  // moves pi (r_L + r_R) along an arc that turns 2 pi (r_R - r_L) / 2l.
  const EstimatedState& s = est.update(counts(1.0, 1.0, 1.0));
  const double arc = std::numbers::pi * (0.05 + 0.045);
  const double turn = 2.0 * std::numbers::pi * (0.045 - 0.05) / 0.32;
  EXPECT_NEAR(s.twist.v_m_s, arc, 1e-12);
  EXPECT_NEAR(s.twist.omega_rad_s, turn, 1e-12);
  EXPECT_NEAR(s.pose.theta_rad, turn, 1e-12);
  // The chord of that arc: length arc sinc(turn / 2), along turn / 2.
  const double chord = arc * std::sin(0.5 * turn) / (0.5 * turn);
  EXPECT_NEAR(s.pose.x_m, chord * std::cos(0.5 * turn), 1e-12);
  EXPECT_NEAR(s.pose.y_m, chord * std::sin(0.5 * turn), 1e-12);
}

TEST(OdometryEstimator, MatchesAnIdealPlantOnAnArc) {
  plant::IdealPlant robot(kRobot);
  robot.reset({});
  OdometryEstimator est(kRobot, {-1.0});
  const auto read = [&] {
    const auto r = robot.read_sensors();
    return EstimatorInput{r.t_s, r.left_counts, r.right_counts, r.imu_yaw_rad, true};
  };
  est.reset({}, read());
  for (int i = 0; i < 1000; ++i) {
    robot.step({5.0, 7.0}, 0.01);
    (void)est.update(read());
  }
  // Only count quantization separates them: 2 pi / 28000 rad of wheel = 10.7 um.
  EXPECT_NEAR(est.state().pose.x_m, robot.true_pose().x_m, 5e-5);
  EXPECT_NEAR(est.state().pose.y_m, robot.true_pose().y_m, 5e-5);
  EXPECT_NEAR(est.state().pose.theta_rad, robot.true_pose().theta_rad, 1e-4);
}

TEST(OdometryEstimator, ImuPullsTheHeadingWithItsTimeConstant) {
  OdometryEstimator est(kRobot, {1.0});
  est.reset({}, counts(0.0, 0, 0, 0.3));  // the IMU's frame is 0.3 rad off the world's
  // The IMU then reports 0.1 rad more than at start, the wheels say no turn.
  for (int i = 1; i <= 1000; ++i) {
    (void)est.update(counts(i * 0.001, 0, 0, 0.4));
  }
  // After one time constant (1 s): 1 - 1/e of the way to 0.1.
  EXPECT_NEAR(est.state().pose.theta_rad, 0.1 * (1.0 - std::exp(-1.0)), 1e-3);
}

}  // namespace
}  // namespace ddmr::estimation
