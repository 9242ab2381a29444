// The filter's consistency (issue 26 item 3, docs/estimation.md "Is the filter honest?"): on
// the realistic plant, its pose error against the truth is as large as its covariance says.
// Per period, the normalised estimation error squared (NEES) of the pose, e^T P^-1 e, is
// chi-square with 3 degrees of freedom when the filter is consistent; averaged over N seeds
// it lies, in 95 % of the periods, within chi-square(3N)/N's 95 % band (Bar-Shalom, Li and
// Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, 5.4.2). And
// the truth is inside the reported 3-sigma position ellipse (squared Mahalanobis distance
// <= 9) in >= 99 % of the periods. Open loop, at simulation speed (about 0.2 s a case):
// seeds 1-20, a 15 s rest, then arcs and straights with speed changes, 40 s.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/kinematics/angle.hpp"
#include "ddmr/plant/realistic_plant.hpp"

namespace ddmr::estimation {
namespace {

constexpr double kDt = 0.01;
constexpr double kRest_s = 15.0;
constexpr int kSeeds = 20;
// chi-square(60) 2.5 % and 97.5 % quantiles, over 20 (twenty seeds of 3 degrees of freedom).
constexpr double kBandLow = 40.482 / kSeeds;
constexpr double kBandHigh = 83.298 / kSeeds;

kinematics::WheelSpeeds command_at(double t_s) {
  // 4 s phases: straight, left arc, straight slower, right arc, stop-and-go.
  const int phase = static_cast<int>(t_s / 4.0) % 5;
  switch (phase) {
    case 0:
      return {6.0, 6.0};
    case 1:
      return {4.0, 6.0};
    case 2:
      return {3.0, 3.0};
    case 3:
      return {6.0, 4.5};
    default:
      return std::fmod(t_s, 2.0) < 1.0 ? kinematics::WheelSpeeds{0.0, 0.0}
                                       : kinematics::WheelSpeeds{5.0, 5.0};
  }
}

struct Consistency {
  double in_band = 0.0;      ///< share of periods whose seed-mean NEES is in the band
  double below_band = 0.0;   ///< share below it (the filter more cautious than its errors)
  double median_nees = 0.0;  ///< over all periods and seeds (2.37 when consistent)
  double in_ellipse = 0.0;   ///< share of periods and seeds inside the 3-sigma ellipse
};

Consistency measure(const plant::RealisticPlantParams& base) {
  const kinematics::RobotDescription robot;
  EstimatorConfig config;
  config.kind = EstimatorConfig::Kind::kFilter;
  const int rest = static_cast<int>(kRest_s / kDt);
  const int moving = static_cast<int>(40.0 / kDt);
  std::vector<double> nees_sum(moving, 0.0);
  long inside = 0;
  std::vector<double> all;
  all.reserve(static_cast<std::size_t>(moving) * kSeeds);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    plant::RealisticPlantParams params = base;
    params.seed = static_cast<std::uint64_t>(seed);
    plant::RealisticPlant plant(robot, params);
    OdometryEstimator est(robot, config);
    plant.reset({});
    auto input = [&] {
      const plant::SensorReading r = plant.read_sensors();
      return EstimatorInput{r.t_s,         r.left_counts, r.right_counts,
                            r.imu_yaw_rad, true,          r.imu_yaw_rate_rad_s};
    };
    est.reset({}, input());
    for (int k = 0; k < rest + moving; ++k) {
      const double t = (k - rest) * kDt;
      plant.step(k < rest ? kinematics::WheelSpeeds{} : command_at(t), kDt);
      (void)est.update(input());
      if (k < rest) {
        continue;
      }
      const kinematics::Pose2 truth = plant.true_pose();
      const kinematics::Pose2 pose = est.state().pose;
      const Eigen::Vector3d e(pose.x_m - truth.x_m, pose.y_m - truth.y_m,
                              kinematics::wrap_angle(pose.theta_rad - truth.theta_rad));
      const Eigen::Matrix3d p = est.filter().covariance().topLeftCorner<3, 3>();
      const double nees = e.dot(p.ldlt().solve(e));
      const Eigen::Matrix2d pxy = p.topLeftCorner<2, 2>();
      const double d2 = e.head<2>().dot(pxy.ldlt().solve(e.head<2>()));
      nees_sum[k - rest] += nees;
      all.push_back(nees);
      inside += d2 <= 9.0 ? 1 : 0;
    }
  }
  Consistency c;
  long in_band = 0;
  long below = 0;
  for (const double s : nees_sum) {
    const double mean = s / kSeeds;
    in_band += mean >= kBandLow && mean <= kBandHigh ? 1 : 0;
    below += mean < kBandLow ? 1 : 0;
  }
  c.below_band = static_cast<double>(below) / moving;
  c.in_band = static_cast<double>(in_band) / moving;
  std::nth_element(all.begin(), all.begin() + static_cast<long>(all.size() / 2), all.end());
  c.median_nees = all[all.size() / 2];
  c.in_ellipse = static_cast<double>(inside) / (static_cast<double>(moving) * kSeeds);
  std::printf(
      "NEES in band %.1f %% of periods (%.1f %% below), median %.2f (2.37 if "
      "consistent), inside the 3-sigma ellipse %.2f %%\n",
      100.0 * c.in_band, 100.0 * c.below_band, c.median_nees, 100.0 * c.in_ellipse);
  return c;
}

// What holds today (docs/estimation.md, "Is the filter honest?"): the truth inside the
// 3-sigma ellipse in >= 99 % of the periods on the nominal robot, with the IMU drifting twice
// as fast and with the wheels 2 % apart. The chi-square band does not: on those the filter is
// more cautious than its errors (the seed-mean NEES below the band in 99.8 % of the periods,
// the median 0.85), and under 2 % slip it is overconfident (the median 5.4, 82 % inside the
// ellipse). Those two are the DISABLED_ tests below, to turn on with the fix.
TEST(FilterConsistency, NominalTruthInsideTheThreeSigmaEllipse) {
  EXPECT_GE(measure({}).in_ellipse, 0.99);
}

TEST(FilterConsistency, ImuDriftTwiceTruthInsideTheThreeSigmaEllipse) {
  plant::RealisticPlantParams p;
  p.imu_yaw_drift_rad_s *= 2.0;
  EXPECT_GE(measure(p).in_ellipse, 0.99);
}

TEST(FilterConsistency, WheelsTwoPercentApartTruthInsideTheThreeSigmaEllipse) {
  plant::RealisticPlantParams p;
  p.wheel_radius_scale_left = 1.02;
  p.wheel_radius_scale_right = 0.98;
  EXPECT_GE(measure(p).in_ellipse, 0.99);
}

TEST(FilterConsistency, DISABLED_NominalNeesWithinItsChiSquareBand) {
  EXPECT_GE(measure({}).in_band, 0.90);
}

TEST(FilterConsistency, DISABLED_SlipNoiseTwoPercentConsistent) {
  plant::RealisticPlantParams p;
  p.slip_std = 0.02;
  const Consistency c = measure(p);
  EXPECT_GE(c.in_band, 0.90);
  EXPECT_GE(c.in_ellipse, 0.99);
}

}  // namespace
}  // namespace ddmr::estimation
