#include "ddmr/estimation/dead_reckoning_covariance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ddmr/estimation/odometry_estimator.hpp"

namespace ddmr::estimation {
namespace {

// The closed forms below are of the first-order model of docs/estimation.md: each wheel's
// distance d per increment has std k |d|; one count c is uniform, c^2 / 12 per wheel.
constexpr double kSlip = 0.005;
constexpr double kCount_m = 1e-5;
constexpr double kHalfTrack_m = 0.15;
constexpr double kQuantisation_m2 = kCount_m * kCount_m / 12.0;

// Straight along +x at constant increments: the along-track variance grows linearly with the
// distance, the heading's too (q per increment), and the cross-track one as the sum of the
// squares of the heading's lever arms: d^2 q (n - 1) n (2n - 1) / 6 (about q D^3 / (3 d)).
TEST(DeadReckoningCovariance, StraightLineGrowsAsTheClosedForm) {
  DeadReckoningCovariance p(kSlip, kCount_m, kCount_m, kHalfTrack_m);
  constexpr int n = 1000;
  constexpr double d = 0.003;
  for (int i = 0; i < n; ++i) {
    p.predict(d, d, 0.0);
  }
  const PoseCovariance c = p.covariance(0.0);
  const double wheel_var = (kSlip * d) * (kSlip * d);
  const double q = 2.0 * wheel_var / (4.0 * kHalfTrack_m * kHalfTrack_m);
  EXPECT_NEAR(c.xx_m2, n * 0.5 * wheel_var + 0.5 * kQuantisation_m2, 1e-9 * c.xx_m2);
  EXPECT_NEAR(c.theta_theta_rad2,
              n * q + 2.0 * kQuantisation_m2 / (4.0 * kHalfTrack_m * kHalfTrack_m),
              1e-9 * c.theta_theta_rad2);
  const double nn = n;
  EXPECT_NEAR(c.yy_m2, d * d * q * (nn - 1) * nn * (2 * nn - 1) / 6.0, 1e-9 * c.yy_m2);
  EXPECT_NEAR(c.y_theta_m_rad, d * q * nn * (nn - 1) / 2.0, 1e-9 * c.y_theta_m_rad);
  EXPECT_NEAR(c.xy_m2, 0.0, 1e-18);
  EXPECT_NEAR(c.x_theta_m_rad, 0.0, 1e-18);
  // Twice the distance, twice the along-track variance (less the bounded quantisation).
  for (int i = 0; i < n; ++i) {
    p.predict(d, d, 0.0);
  }
  EXPECT_NEAR(p.covariance(0.0).xx_m2 - 0.5 * kQuantisation_m2,
              2.0 * (c.xx_m2 - 0.5 * kQuantisation_m2), 1e-9 * c.xx_m2);
}

// A spin in place: the heading's variance is the two wheels' noise through 1 / 2l, and the
// centre, which does not move, still spreads by the mean of the two wheels' noise.
TEST(DeadReckoningCovariance, SpinInPlaceFromTheTwoWheelsNoise) {
  DeadReckoningCovariance p(kSlip, kCount_m, kCount_m, kHalfTrack_m);
  constexpr int n = 500;
  constexpr double d = 0.002;
  double heading = 0.0;
  for (int i = 0; i < n; ++i) {
    p.predict(-d, d, heading);
    heading += d / kHalfTrack_m;
  }
  const PoseCovariance c = p.covariance(heading);
  const double wheel_var = (kSlip * d) * (kSlip * d);
  const double track2 = 4.0 * kHalfTrack_m * kHalfTrack_m;
  EXPECT_NEAR(c.theta_theta_rad2, (n * 2.0 * wheel_var + 2.0 * kQuantisation_m2) / track2,
              1e-9 * c.theta_theta_rad2);
  EXPECT_NEAR(c.xx_m2 + c.yy_m2, 0.5 * (n * wheel_var + kQuantisation_m2),
              1e-9 * (c.xx_m2 + c.yy_m2));
  EXPECT_NEAR(c.x_theta_m_rad, 0.0, 1e-15);
  EXPECT_NEAR(c.y_theta_m_rad, 0.0, 1e-15);
}

// The blend's fixed gain g: P+ = (1 - g)^2 (P + q) + g^2 R has the fixed point
// ((1 - g)^2 q + g^2 R) / (1 - (1 - g)^2): bounded, where dead reckoning grows without end.
TEST(DeadReckoningCovariance, TheBlendBoundsTheHeadingVariance) {
  DeadReckoningCovariance p(kSlip, 0.0, 0.0, kHalfTrack_m);
  constexpr double d = 0.003;
  constexpr double gain = 0.01 / (30.0 + 0.01);  // 100 Hz, tau 30 s
  constexpr double reading_var = 0.01 * 0.01;
  for (int i = 0; i < 200000; ++i) {
    p.predict(d, d, 0.0);
    p.blend_heading(gain, reading_var);
  }
  const double q = 2.0 * (kSlip * d) * (kSlip * d) / (4.0 * kHalfTrack_m * kHalfTrack_m);
  const double keep2 = (1.0 - gain) * (1.0 - gain);
  const double fixed_point = (keep2 * q + gain * gain * reading_var) / (1.0 - keep2);
  EXPECT_NEAR(p.covariance(0.0).theta_theta_rad2, fixed_point, 1e-6 * fixed_point);
}

TEST(DeadReckoningCovariance, CarriedSpreadsTheHeadingIntoPosition) {
  PoseCovariance c;
  c.theta_theta_rad2 = 1e-4;
  // 0.03 m along +y (heading pi/2): x moves by -0.03 theta.
  const PoseCovariance moved = carried(c, 0.03, std::numbers::pi / 2);
  EXPECT_NEAR(moved.xx_m2, 0.03 * 0.03 * 1e-4, 1e-15);
  EXPECT_NEAR(moved.yy_m2, 0.0, 1e-15);
  EXPECT_NEAR(moved.x_theta_m_rad, -0.03 * 1e-4, 1e-15);
  EXPECT_DOUBLE_EQ(moved.theta_theta_rad2, 1e-4);
}

// Every estimator reports a covariance: the filter its own top-left block, the others dead
// reckoning's, from the counts as they come.
constexpr double kCounts = 28000.0;
const kinematics::RobotDescription kRobot{{0.0475, 0.3}, 10.0, 40.0, kCounts};

EstimatorInput at(double t, std::int64_t left, std::int64_t right) {
  return {t, left, right, 0.0, true};
}

TEST(DeadReckoningCovariance, EveryEstimatorReportsOne) {
  EstimatorConfig filter_config;
  filter_config.kind = EstimatorConfig::Kind::kFilter;
  for (const EstimatorConfig& config : {EstimatorConfig{-1.0}, EstimatorConfig{}, filter_config}) {
    OdometryEstimator est(kRobot, config);
    est.reset({}, at(0.0, 0, 0));
    for (int i = 1; i <= 100; ++i) {
      (void)est.update(at(0.01 * i, 200 * i, 200 * i));
    }
    const PoseCovariance& c = est.state().pose_covariance;
    EXPECT_GT(c.xx_m2, 0.0);
    EXPECT_GT(c.theta_theta_rad2, 0.0);
    if (config.kind == EstimatorConfig::Kind::kFilter) {
      EXPECT_EQ(c.xx_m2, est.filter().covariance()(PoseFilter::kX, PoseFilter::kX));
      EXPECT_EQ(c.theta_theta_rad2,
                est.filter().covariance()(PoseFilter::kTheta, PoseFilter::kTheta));
    }
  }
  // Pure odometry, 100 increments of 200 counts a wheel: the straight line's closed form.
  OdometryEstimator est(kRobot, {-1.0});
  est.reset({}, at(0.0, 0, 0));
  for (int i = 1; i <= 100; ++i) {
    (void)est.update(at(0.01 * i, 200 * i, 200 * i));
  }
  const double count_m = 2.0 * std::numbers::pi * 0.0475 / kCounts;
  const double slip = PoseFilterConfig{}.wheel_slip_fraction * 200 * count_m;
  EXPECT_NEAR(est.state().pose_covariance.xx_m2,
              100 * 0.5 * slip * slip + 0.5 * count_m * count_m / 12.0,
              1e-9 * est.state().pose_covariance.xx_m2);
}

}  // namespace
}  // namespace ddmr::estimation
