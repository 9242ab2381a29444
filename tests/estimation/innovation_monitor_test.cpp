#include "ddmr/estimation/innovation_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/kinematics/angle.hpp"
#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::estimation {
namespace {

constexpr double kRadius = 0.0475;
constexpr double kSeparation = 0.3;
constexpr double kCounts = 28000.0;
constexpr double kDt = 0.01;
const kinematics::RobotDescription kRobot{{kRadius, kSeparation}, 10.0, 40.0, kCounts};

/// A robot at 100 Hz with its encoders, the IMU's yaw (drift and white noise) and gyro (the
/// same drift as its bias, white noise). Each wheel a first-order motor (50 ms); its ground
/// distance is its turn times the radius times `ground_left` / `ground_right` (1: no slip;
/// 0: the wheel spins in the air).
struct Robot {
  kinematics::Pose2 truth;
  double t_s = 0.0;
  double left_rad = 0.0;
  double right_rad = 0.0;
  double rate_rad_s = 0.0;
  double ground_left = 1.0;
  double ground_right = 1.0;
  double drift_rad_s = 0.0002;
  std::mt19937 rng{11};
  std::normal_distribution<double> normal{0.0, 1.0};

  EstimatorInput reading() {
    const double scale = kCounts / (2.0 * std::numbers::pi);
    return {t_s,
            static_cast<std::int64_t>(std::floor(left_rad * scale)),
            static_cast<std::int64_t>(std::floor(right_rad * scale)),
            kinematics::wrap_angle(truth.theta_rad + drift_rad_s * t_s + 0.002 * normal(rng)),
            true,
            rate_rad_s + drift_rad_s + 0.01 * normal(rng)};
  }
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;

  void step(double left_command, double right_command) {
    constexpr int kSubsteps = 20;
    const double h = kDt / kSubsteps;
    const double alpha = 1.0 - std::exp(-h / 0.05);
    for (int i = 0; i < kSubsteps; ++i) {
      const double l0 = left_rad_s;
      const double r0 = right_rad_s;
      left_rad_s += alpha * (left_command - left_rad_s);
      right_rad_s += alpha * (right_command - right_rad_s);
      const double d_left = 0.5 * (l0 + left_rad_s) * h;
      const double d_right = 0.5 * (r0 + right_rad_s) * h;
      left_rad += d_left;
      right_rad += d_right;
      const double dl = kRadius * ground_left * d_left;
      const double dr = kRadius * ground_right * d_right;
      truth = kinematics::integrate_displacement(truth, 0.5 * (dl + dr), (dr - dl) / kSeparation);
    }
    rate_rad_s = kRadius * (ground_right * right_rad_s - ground_left * left_rad_s) / kSeparation;
    t_s += kDt;
  }
  /// Drives for `seconds`, folding each reading into `est`; returns the first time the
  /// health was at least `level` (negative: never).
  double drive(OdometryEstimator& est, double l, double r, double seconds,
               EstimateLevel level = EstimateLevel::kDegraded) {
    double first = -1.0;
    for (int i = 0; i < static_cast<int>(std::lround(seconds / kDt)); ++i) {
      step(l, r);
      if (est.update(reading()).health.level >= level && first < 0.0) {
        first = t_s;
      }
    }
    return first;
  }
};

OdometryEstimator filter() {
  EstimatorConfig c;
  c.kind = EstimatorConfig::Kind::kFilter;
  return OdometryEstimator(kRobot, c);
}

// The sensors agree within their noise on a drive of curves and stops: never degraded.
TEST(InnovationMonitor, SensorsThatAgreeStayOk) {
  OdometryEstimator est = filter();
  Robot robot;
  est.reset({}, robot.reading());
  EXPECT_LT(robot.drive(est, 0.0, 0.0, 5.0), 0.0);
  EXPECT_LT(robot.drive(est, 6.0, 5.0, 10.0), 0.0);
  EXPECT_LT(robot.drive(est, 3.0, 6.0, 10.0), 0.0);
  EXPECT_LT(robot.drive(est, 0.0, 0.0, 2.0), 0.0);
  EXPECT_EQ(est.state().health.level, EstimateLevel::kOk);
}

// A push of 0.2 rad the wheels slid through (issue 26: reported within 0.5 s): the IMU yaw
// jumps, the encoders do not; the estimate is degraded with that reason, the heading is the
// IMU's again, and the jump's size is reported.
TEST(InnovationMonitor, APushIsReportedWithinHalfASecondAndTheHeadingFollowsTheImu) {
  OdometryEstimator est = filter();
  Robot robot;
  est.reset({}, robot.reading());
  ASSERT_LT(robot.drive(est, 6.0, 6.0, 5.0), 0.0);
  robot.truth.theta_rad += 0.2;
  const double pushed_at = robot.t_s;
  const double reported = robot.drive(est, 6.0, 6.0, 2.0);
  ASSERT_GE(reported, 0.0);
  EXPECT_LE(reported - pushed_at, 0.5);
  const EstimateHealth& h = est.state().health;
  EXPECT_EQ(h.level, EstimateLevel::kDegraded);
  EXPECT_EQ(h.reason, EstimateReason::kHeadingJumped);
  EXPECT_NEAR(h.heading_jump_rad, 0.2, 0.01);
  EXPECT_NEAR(est.state().pose.theta_rad, robot.truth.theta_rad, 0.01);
}

// A control period without a fresh frame hands the estimator the last reading again (same
// t_s): it corrects nothing. An outlier yaw repeated so is still one reading, not three that
// agree (a "push"), and a good one repeated does not shrink the covariance.
TEST(InnovationMonitor, ARepeatedReadingIsOneMeasurement) {
  OdometryEstimator est = filter();
  Robot robot;
  est.reset({}, robot.reading());
  ASSERT_LT(robot.drive(est, 6.0, 6.0, 5.0), 0.0);
  robot.step(6.0, 6.0);
  EstimatorInput outlier = robot.reading();
  outlier.imu_yaw_rad += 0.3;
  (void)est.update(outlier);
  const double theta_variance = est.state().pose_covariance.theta_theta_rad2;
  for (int i = 0; i < 10; ++i) {
    (void)est.update(outlier);
  }
  EXPECT_EQ(est.state().health.level, EstimateLevel::kOk);
  EXPECT_EQ(est.state().pose_covariance.theta_theta_rad2, theta_variance);
  robot.step(6.0, 6.0);
  const EstimatorInput good = robot.reading();
  (void)est.update(good);
  const double after_one = est.state().pose_covariance.theta_theta_rad2;
  for (int i = 0; i < 10; ++i) {
    (void)est.update(good);
  }
  EXPECT_EQ(est.state().pose_covariance.theta_theta_rad2, after_one);
  EXPECT_EQ(est.state().health.level, EstimateLevel::kOk);
}

// Slip: each wheel's ground distance off its turn by 3 % (std, each period) while driving
// straight, 15 times the configured slip (0.2 %): the gyro sees the robot turn, the encoders
// do not. Degraded (the wheels' noise seen at about 15 times the configured), and the heading
// is the gyro's: within a fifth of odometry's error. (A constant slip of one wheel is a
// radius mismatch: the filter learns it as one, and rightly so.)
TEST(InnovationMonitor, SlipIsReportedAndTheGyroLeads) {
  OdometryEstimator est = filter();
  OdometryEstimator odometry(kRobot, {-1.0});
  Robot robot;
  est.reset({}, robot.reading());
  odometry.reset({}, robot.reading());
  std::mt19937 slip_rng(5);
  std::normal_distribution<double> slip(0.0, 0.03);
  for (int i = 0; i < 500; ++i) {
    robot.ground_left = 1.0 + slip(slip_rng);
    robot.ground_right = 1.0 + slip(slip_rng);
    robot.step(6.0, 6.0);
    const EstimatorInput in = robot.reading();
    (void)est.update(in);
    (void)odometry.update(in);
  }
  EXPECT_EQ(est.state().health.level, EstimateLevel::kDegraded);
  EXPECT_EQ(est.state().health.reason, EstimateReason::kWheelsDisagreeWithGyro);
  EXPECT_GT(est.state().health.slip_ratio, 8.0);
  EXPECT_LT(est.state().health.slip_ratio, 30.0);
  const double odometry_error = std::abs(odometry.state().pose.theta_rad - robot.truth.theta_rad);
  EXPECT_GT(odometry_error, 3e-3);  // this seed's: about one sigma of its random walk
  EXPECT_LT(std::abs(est.state().pose.theta_rad - robot.truth.theta_rad), 0.2 * odometry_error);
}

// A wheel off the floor: the left wheel turns, the robot does not move, for more than
// lost_after_s: lost, with the reason.
TEST(InnovationMonitor, AWheelOffTheFloorIsLost) {
  OdometryEstimator est = filter();
  Robot robot;
  est.reset({}, robot.reading());
  robot.ground_left = 0.0;
  const double lost = robot.drive(est, 6.0, 0.0, 3.0, EstimateLevel::kLost);
  ASSERT_GE(lost, 0.0);
  EXPECT_LE(lost, 2.0);
  EXPECT_EQ(est.state().health.reason, EstimateReason::kWheelsDisagreeWithGyro);
}

// No valid IMU reading for longer than imu_missing_s: degraded; valid again: ok after
// recover_s.
TEST(InnovationMonitor, AMissingImuDegradesAndRecovers) {
  OdometryEstimator est = filter();
  Robot robot;
  est.reset({}, robot.reading());
  for (int i = 0; i < 100; ++i) {
    robot.step(6.0, 6.0);
    EstimatorInput in = robot.reading();
    in.imu_valid = false;
    (void)est.update(in);
  }
  EXPECT_EQ(est.state().health.reason, EstimateReason::kImuMissing);
  (void)robot.drive(est, 6.0, 6.0, 1.5);
  EXPECT_EQ(est.state().health.level, EstimateLevel::kOk);
}

TEST(EstimateHealth, NamesEachLevelAndReason) {
  EXPECT_STREQ(level_name(EstimateLevel::kOk), "ok");
  EXPECT_STREQ(level_name(EstimateLevel::kDegraded), "degraded");
  EXPECT_STREQ(level_name(EstimateLevel::kLost), "lost");
  EXPECT_NE(std::string(reason_text(EstimateReason::kHeadingJumped)).find("unobservable"),
            std::string::npos);
}

}  // namespace
}  // namespace ddmr::estimation
