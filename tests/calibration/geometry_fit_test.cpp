#include "ddmr/calibration/geometry_fit.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace ddmr::calibration {
namespace {

using P = GeometryEstimate;

// Synthetic runs built by the closed forms of a differential drive, independently of the
// fit: wheel angles phi_L, phi_R turn the robot by (r_R phi_R - r_L phi_L) / b along an arc of
// length (r_L phi_L + r_R phi_R) / 2, whose chord is arc sin(turn / 2) / (turn / 2); the IMU
// reads the heading plus drift t.
struct Truth {
  double r_left_m = 0.048925;
  double r_right_m = 0.0475;
  double separation_m = 0.294;
  double drift_rad_s = 2e-4;
};

struct Leg {
  Segment::Kind kind;
  double phi_left_rad;
  double phi_right_rad;
};

constexpr double kCountsPerRev = 28000.0;
constexpr int kWindowSamples = 125;
constexpr double kImuNoiseRad = 0.002;

struct Synthetic {
  CalibrationRecord record;
  std::vector<double> lengths_m;
};

/// `turn_noise`, when set, adds to each leg's true turn what the encoders do not see (slip).
Synthetic synthesize(const Truth& truth, const std::vector<Leg>& legs,
                     std::mt19937_64* turn_rng = nullptr, double turn_noise_rad = 0.0) {
  Synthetic s;
  s.record.encoder_counts_per_rev = kCountsPerRev;
  double t = 0.0;
  double heading = 0.3;
  std::int64_t left = 0;
  std::int64_t right = 0;
  const auto stop = [&] {
    RestRecord r;
    r.first = {kWindowSamples, t + 1.125, heading + truth.drift_rad_s * (t + 1.125),
               kImuNoiseRad * kImuNoiseRad};
    r.second = {kWindowSamples, t + 2.375, heading + truth.drift_rad_s * (t + 2.375),
                kImuNoiseRad * kImuNoiseRad};
    r.left_counts = left;
    r.right_counts = right;
    s.record.rests.push_back(r);
    t += 3.0;
  };
  const double counts_per_rad = kCountsPerRev / (2.0 * std::numbers::pi);
  stop();
  std::normal_distribution<double> normal;
  for (const Leg& leg : legs) {
    const auto dl = std::llround(leg.phi_left_rad * counts_per_rad);
    const auto dr = std::llround(leg.phi_right_rad * counts_per_rad);
    left += dl;
    right += dr;
    const double phi_l = static_cast<double>(dl) / counts_per_rad;
    const double phi_r = static_cast<double>(dr) / counts_per_rad;
    const double turn = (truth.r_right_m * phi_r - truth.r_left_m * phi_l) / truth.separation_m;
    const double arc = 0.5 * (truth.r_left_m * phi_l + truth.r_right_m * phi_r);
    heading += turn + (turn_rng != nullptr ? turn_noise_rad * normal(*turn_rng) : 0.0);
    s.record.motions.push_back(leg.kind);
    if (leg.kind == Segment::Kind::kStraight) {
      s.lengths_m.push_back(std::abs(arc) * std::sin(0.5 * turn) / (0.5 * turn));
    }
    t += 10.0;
    stop();
  }
  return s;
}

/// The procedure's legs: straights that hold their heading within a few mrad (the wheels
/// in the ratio of the radii, a little off), spins of two turns, two repeats.
std::vector<Leg> procedure_legs(const Truth& truth) {
  const double ratio = truth.r_left_m / truth.r_right_m;
  const double phi = 2.0 / truth.r_left_m;                                         // 2 m
  const double spin = 4.0 * std::numbers::pi * 0.5 * truth.separation_m / 0.0487;  // 2 turns
  using K = Segment::Kind;
  return {{K::kStraight, phi, phi * ratio + 0.02},
          {K::kStraight, -phi, -phi * ratio + 0.01},
          {K::kSpin, -spin, spin},
          {K::kSpin, spin * 1.001, -spin},
          {K::kStraight, phi, phi * ratio - 0.015},
          {K::kStraight, -phi, -phi * ratio},
          {K::kSpin, -spin, spin * 0.999},
          {K::kSpin, spin, -spin}};
}

FitOptions options() {
  FitOptions o;
  o.initial = {0.0475, 0.3};  // as built: 3 % and 2 % from the truth
  return o;
}

TEST(GeometryFit, RecoversTheClosedFormGeometryExactly) {
  const Truth truth;
  const Synthetic s = synthesize(truth, procedure_legs(truth));
  const GeometryEstimate e = fit_geometry(s.record, s.lengths_m, options());
  EXPECT_NEAR(e.value[P::kLeftRadius], truth.r_left_m, 1e-12);
  EXPECT_NEAR(e.value[P::kRightRadius], truth.r_right_m, 1e-12);
  EXPECT_NEAR(e.value[P::kSeparation], truth.separation_m, 1e-11);
  EXPECT_NEAR(e.value[P::kYawDrift], truth.drift_rad_s, 1e-12);
  // 9 stops + 8 legs' turns + 4 lengths, 4 unknowns.
  EXPECT_EQ(e.equations, 21);
  EXPECT_EQ(e.degrees_of_freedom, 17);
  EXPECT_LT(e.residual_scale, 1e-6);
  for (const double scale : e.noise_scale) {
    EXPECT_EQ(scale, 1.0);
  }
  const kinematics::DiffDriveGeometry g = e.geometry();
  EXPECT_DOUBLE_EQ(g.left_radius_m(), e.value[P::kLeftRadius]);
  EXPECT_DOUBLE_EQ(g.right_radius_m(), e.value[P::kRightRadius]);
  EXPECT_DOUBLE_EQ(g.wheel_separation_m, e.value[P::kSeparation]);
}

/// Monte Carlo: the standard errors the fit states are the scatter its estimates have.
struct Coverage {
  // r_L, r_R, b, drift, and r_R / r_L.
  std::array<double, 5> error_rms{};
  std::array<double, 5> stated_sigma_mean{};
  std::array<double, 5> within_2_sigma{};
};

Coverage monte_carlo(const Truth& truth, int trials, double turn_noise_rad,
                     std::array<double, 3>* mean_noise_scale = nullptr) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  Coverage c;
  const double window_sigma = kImuNoiseRad / std::sqrt(kWindowSamples);
  for (int k = 0; k < trials; ++k) {
    Synthetic s = synthesize(truth, procedure_legs(truth), &rng, turn_noise_rad);
    for (RestRecord& r : s.record.rests) {
      r.first.yaw_mean_rad += window_sigma * normal(rng);
      r.second.yaw_mean_rad += window_sigma * normal(rng);
    }
    for (double& l : s.lengths_m) {
      l += 0.002 * normal(rng);
    }
    const GeometryEstimate e = fit_geometry(s.record, s.lengths_m, options());
    const auto [ratio, ratio_sigma] = e.radius_ratio();
    const double value[5] = {e.value[0], e.value[1], e.value[2], e.value[3], ratio};
    const double sigma[5] = {e.std_error(P::kLeftRadius), e.std_error(P::kRightRadius),
                             e.std_error(P::kSeparation), e.std_error(P::kYawDrift), ratio_sigma};
    const double t[5] = {truth.r_left_m, truth.r_right_m, truth.separation_m, truth.drift_rad_s,
                         truth.r_right_m / truth.r_left_m};
    for (int i = 0; i < 5; ++i) {
      const double err = value[i] - t[i];
      c.error_rms[i] += err * err / trials;
      c.stated_sigma_mean[i] += sigma[i] / trials;
      c.within_2_sigma[i] += (std::abs(err) < 2.0 * sigma[i] ? 1.0 : 0.0) / trials;
    }
    if (mean_noise_scale != nullptr) {
      for (std::size_t g = 0; g < 3; ++g) {
        (*mean_noise_scale)[g] += e.noise_scale[g] / trials;
      }
    }
  }
  for (double& v : c.error_rms) {
    v = std::sqrt(v);
  }
  return c;
}

TEST(GeometryFit, StatedStandardErrorsAreTheScatterOfTheEstimates) {
  // The IMU's noise at the stops and 2 mm on each measured leg, nothing else.
  const Coverage c = monte_carlo(Truth{}, 400, 0.0);
  for (int i = 0; i < 5; ++i) {
    // The stated sigma is at least the a-priori one (the groups are never weighted up), so
    // it may sit a little above the true scatter, not below.
    EXPECT_GT(c.stated_sigma_mean[i], 0.85 * c.error_rms[i]) << i;
    EXPECT_LT(c.stated_sigma_mean[i], 1.4 * c.error_rms[i]) << i;
    EXPECT_GT(c.within_2_sigma[i], 0.9) << i;
  }
  // 2 m legs measured to 2 mm: the radii to about a millimetre in a metre, their ratio
  // (from the IMU's turns) twenty times better.
  EXPECT_LT(c.error_rms[P::kLeftRadius] / 0.0489, 1e-3);
  EXPECT_LT(c.error_rms[4], 5e-5);
}

TEST(GeometryFit, SlipBetweenTheStopsIsWeightedDownAndStated) {
  // Each leg turns 2 mrad more or less than its wheels say (what wheel slip does), ten times
  // the IMU's noise on a leg's turn: the legs' turns are weighted down, and the stated
  // sigmas grow with them.
  std::array<double, 3> noise{};
  const Coverage c = monte_carlo(Truth{}, 400, 2e-3, &noise);
  EXPECT_GT(noise[static_cast<int>(EquationGroup::kLegYaw)], 4.0);
  EXPECT_LT(noise[static_cast<int>(EquationGroup::kStopYaw)], 1.3);
  for (const int i : {0, 1, 2, 4}) {
    EXPECT_GT(c.within_2_sigma[i], 0.85) << i;
    EXPECT_GT(c.stated_sigma_mean[i], 0.7 * c.error_rms[i]) << i;
  }
}

TEST(GeometryFit, RefusesARunThatCannotDetermineTheGeometry) {
  const Truth truth;
  Synthetic s = synthesize(truth, procedure_legs(truth));
  std::vector<double> short_of_one = s.lengths_m;
  short_of_one.pop_back();
  EXPECT_THROW((void)fit_geometry(s.record, short_of_one, options()), std::invalid_argument);
  Synthetic moved = s;
  moved.record.rests[3].count_spread = 40;  // a wheel turned during the stop
  EXPECT_THROW((void)fit_geometry(moved.record, moved.lengths_m, options()), std::invalid_argument);
  // Straight legs only: nothing tells the separation from the radii.
  using K = Segment::Kind;
  const Synthetic straights =
      synthesize(truth, {{K::kStraight, 40.0, 41.2}, {K::kStraight, -40.0, -41.2}});
  EXPECT_THROW((void)fit_geometry(straights.record, straights.lengths_m, options()),
               std::invalid_argument);
  Synthetic no_imu = s;
  no_imu.record.rests[0].first.samples = 0;
  EXPECT_THROW((void)fit_geometry(no_imu.record, no_imu.lengths_m, options()),
               std::invalid_argument);
}

}  // namespace
}  // namespace ddmr::calibration
