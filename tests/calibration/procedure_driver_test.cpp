#include "ddmr/calibration/procedure_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support/rt_probe.hpp"
#include "ddmr/kinematics/angle.hpp"
#include "ddmr/plant/ideal_plant.hpp"
#include "ddmr/plant/realistic_plant.hpp"

namespace ddmr::calibration {
namespace {

constexpr double kDt = 0.01;

estimation::EstimatorInput input(const plant::SensorReading& r) {
  return {r.t_s, r.left_counts, r.right_counts, r.imu_yaw_rad, true};
}

/// Drives the whole plan on `robot`; the true pose at each stop's end, and the length of
/// the true path since the stop before (`path_m`, when given).
std::vector<kinematics::Pose2> drive(ProcedureDriver& driver, plant::Plant& robot,
                                     test::RtProbeCounts* during = nullptr,
                                     std::vector<double>* path_m = nullptr) {
  std::vector<kinematics::Pose2> stops(driver.record().rests.size());
  std::vector<double> paths(stops.size(), 0.0);
  robot.reset({});
  double path = 0.0;
  const test::RtProbeCounts before = test::rt_probe_counts();
  for (int k = 0; k < 100000; ++k) {
    const ProcedureDriver::Output o = driver.step(input(robot.read_sensors()));
    if (o.rest_closed >= 0) {
      stops[static_cast<std::size_t>(o.rest_closed)] = robot.true_pose();
      paths[static_cast<std::size_t>(o.rest_closed)] = path;
      path = 0.0;
    }
    if (o.finished) {
      break;
    }
    const kinematics::Pose2 a = robot.true_pose();
    robot.step(o.command, kDt);
    path += std::hypot(robot.true_pose().x_m - a.x_m, robot.true_pose().y_m - a.y_m);
  }
  if (path_m != nullptr) {
    *path_m = paths;
  }
  if (during != nullptr) {
    const test::RtProbeCounts after = test::rt_probe_counts();
    during->allocations = after.allocations - before.allocations;
    during->mutex_locks = after.mutex_locks - before.mutex_locks;
  }
  return stops;
}

TEST(ProcedureDriver, DrivesThePlanOnARobotItKnows) {
  const kinematics::RobotDescription robot;  // the paper's, believed and true
  ProcedureDriver driver({}, robot);
  plant::IdealPlant plant(robot);
  test::RtProbeCounts during;
  const std::vector<kinematics::Pose2> stops = drive(driver, plant, &during);
  ASSERT_EQ(stops.size(), 9u);
  // Each straight leg 2 m along the heading it started with, then back; each spin two
  // whole turns, one way then the other: the robot ends where it began.
  EXPECT_NEAR(stops[1].x_m, 2.0, 1e-3);
  EXPECT_NEAR(stops[1].y_m, 0.0, 1e-3);
  EXPECT_NEAR(stops[2].x_m, 0.0, 1e-3);
  for (const kinematics::Pose2& p : stops) {
    EXPECT_NEAR(p.theta_rad, 0.0, 1e-3);
  }
  EXPECT_NEAR(std::hypot(stops.back().x_m, stops.back().y_m), 0.0, 2e-3);
  // The record: every stop still (no count changed), both halves of every stop sampled
  // ((3 s - 0.5 s settling) / 2 at 100 Hz).
  const CalibrationRecord& r = driver.record();
  ASSERT_EQ(r.motions.size(), 8u);
  EXPECT_EQ(r.motions[0], Segment::Kind::kStraight);
  EXPECT_EQ(r.motions[2], Segment::Kind::kSpin);
  for (const RestRecord& rest : r.rests) {
    EXPECT_EQ(rest.count_spread, 0);
    EXPECT_NEAR(rest.first.samples, 125, 1);
    EXPECT_NEAR(rest.second.samples, 125, 1);
    EXPECT_NEAR(rest.second.t_mean_s - rest.first.t_mean_s, 1.25, 0.02);
  }
  // The stops' yaw is unwrapped: after the first spin (two turns counter-clockwise) 4 pi.
  EXPECT_NEAR(r.rests[3].first.yaw_mean_rad, 4.0 * std::numbers::pi, 1e-2);
  EXPECT_NEAR(r.rests[4].first.yaw_mean_rad, 0.0, 1e-2);
  // On the control thread: nothing allocated or locked once it was built.
  EXPECT_EQ(during.allocations, 0u);
  EXPECT_EQ(during.mutex_locks, 0u);
}

TEST(ProcedureDriver, StraightLegsHoldTheImuHeadingOnUnequalWheels) {
  // The left wheel 3 % bigger than believed: open loop, equal wheel speeds would turn the
  // robot by 0.03 r phi / b = 0.2 rad over a 2 m leg. The heading hold (gain k = 2 /s) meets
  // the turn rate this causes, 0.03 r w / b = 0.03 x 0.0475 x 4.2 / 0.3 = 0.02 rad/s at
  // 0.2 m/s, with a steady error of 0.02 / k = 0.01 rad.
  const kinematics::RobotDescription robot;
  plant::RealisticPlantParams params;
  params.wheel_radius_scale_left = 1.03;
  params.imu_yaw_noise_rad = 0.0;
  params.imu_yaw_drift_rad_s = 0.0;
  plant::RealisticPlant plant(robot, params);
  ProcedureDriver driver({}, robot);
  std::vector<double> path;
  const std::vector<kinematics::Pose2> stops = drive(driver, plant, nullptr, &path);
  for (const std::size_t leg : {1u, 2u, 5u, 6u}) {
    const kinematics::Pose2& a = stops[leg - 1];
    const kinematics::Pose2& b = stops[leg];
    EXPECT_LT(std::abs(kinematics::wrap_angle(b.theta_rad - a.theta_rad)), 0.011) << leg;
    // So the straight is straight: its chord, which a tape measures, is its arc, which the
    // wheels roll, to 1e-5.
    EXPECT_GT(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) / path[leg], 1.0 - 1e-5) << leg;
  }
  // 2 m as the robot believes it, 1.5 % further in truth (the mean radius is 1.5 % bigger).
  EXPECT_NEAR(path[1], 2.0 * 1.015, 0.005);
}

TEST(ProcedureDriver, TheProbeSeesAnAllocation) {
  const test::RtProbeCounts a = test::rt_probe_counts();
  ProcedureDriver driver({}, kinematics::RobotDescription{});  // allocates its record
  const test::RtProbeCounts b = test::rt_probe_counts();
  EXPECT_GT(b.allocations - a.allocations, 0u);
}

}  // namespace
}  // namespace ddmr::calibration
