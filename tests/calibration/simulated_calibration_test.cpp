#include "ddmr/calibration/simulated_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ddmr/calibration/geometry_fit.hpp"
#include "ddmr/calibration/true_geometry.hpp"
#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/sim/simulation.hpp"

namespace ddmr::calibration {
namespace {

using P = GeometryEstimate;

/// The paper's path on the realistic plant with the tuned variable PID (the issue's
/// scenario: 4 mm with the true geometry), with the plant's wheels as given. IMU noise
/// and drift are on (the plant's defaults); `slip` is the wheels' slip noise.
scenario::Scenario paper_path(double left, double right, double separation, double slip = 0.0,
                              std::uint64_t seed = 1) {
  scenario::Scenario s = config::load_scenario(DDMR_SOURCE_DIR "/config/tuned/variable_pid.yaml");
  s.realistic.wheel_radius_scale_left = left;
  s.realistic.wheel_radius_scale_right = right;
  s.realistic.wheel_separation_scale = separation;
  s.realistic.slip_std = slip;
  s.realistic.seed = seed;
  return s;
}

double max_error_mm(const scenario::Scenario& s) {
  return sim::run_simulation(s).summary.e_max_m * 1e3;
}

struct Calibrated {
  SimulatedCalibration run;
  GeometryEstimate estimate;
  scenario::Scenario scenario;  ///< the input with robot.calibrated set
};

Calibrated calibrate(const scenario::Scenario& s) {
  Calibrated c;
  const TapeMeasureConfig tape;  // 2 mm, read to 1 mm
  c.run = run_simulated_calibration(s, {}, tape);
  FitOptions o;
  o.initial = s.robot.geometry;
  o.length_sigma_m = tape.reading_sigma_m();
  c.estimate = fit_geometry(c.run.record, c.run.measured_leg_lengths_m, o);
  c.scenario = s;
  c.scenario.robot.calibrated = c.estimate.geometry();
  return c;
}

/// (estimate - truth) / sigma for r_L, r_R, b.
std::array<double, 3> sigmas_off(const Calibrated& c, const scenario::Scenario& s) {
  const kinematics::DiffDriveGeometry t = true_geometry(s);
  const GeometryEstimate& e = c.estimate;
  return {(e.value[P::kLeftRadius] - *t.wheel_radius_left_m) / e.std_error(P::kLeftRadius),
          (e.value[P::kRightRadius] - *t.wheel_radius_right_m) / e.std_error(P::kRightRadius),
          (e.value[P::kSeparation] - t.wheel_separation_m) / e.std_error(P::kSeparation)};
}

void print(const char* name, double before, double after, const Calibrated& c,
           const scenario::Scenario& s) {
  const kinematics::DiffDriveGeometry t = true_geometry(s);
  const GeometryEstimate& e = c.estimate;
  std::printf(
      "%s: e_max %.1f mm -> %.2f mm; r_L %.4f +- %.4f mm (true %.4f), r_R %.4f +- %.4f mm "
      "(true %.4f), b %.3f +- %.3f mm (true %.3f); run %.1f s\n",
      name, before, after, e.value[P::kLeftRadius] * 1e3, e.std_error(P::kLeftRadius) * 1e3,
      *t.wheel_radius_left_m * 1e3, e.value[P::kRightRadius] * 1e3,
      e.std_error(P::kRightRadius) * 1e3, *t.wheel_radius_right_m * 1e3,
      e.value[P::kSeparation] * 1e3, e.std_error(P::kSeparation) * 1e3, t.wheel_separation_m * 1e3,
      c.run.duration_s);
}

TEST(SimulatedCalibration, ALeftWheelThreePerCentBigIsCalibratedBackWithinTenMillimetres) {
  const scenario::Scenario s = paper_path(1.03, 1.0, 1.0);
  const double before = max_error_mm(s);
  EXPECT_GT(before, 500.0);  // the 872 mm
  const Calibrated c = calibrate(s);
  const double after = max_error_mm(c.scenario);
  print("left +3 %", before, after, c, s);
  EXPECT_LT(after, 10.0);
  for (const double off : sigmas_off(c, s)) {
    EXPECT_LT(std::abs(off), 3.0);
  }
}

TEST(SimulatedCalibration, BothWheelsBigAndTheSeparationSmallAreCalibratedBack) {
  const scenario::Scenario s = paper_path(1.03, 1.03, 0.98);
  const double before = max_error_mm(s);
  EXPECT_GT(before, 100.0);
  const Calibrated c = calibrate(s);
  const double after = max_error_mm(c.scenario);
  print("both +3 %, b -2 %", before, after, c, s);
  EXPECT_LT(after, 10.0);
  for (const double off : sigmas_off(c, s)) {
    EXPECT_LT(std::abs(off), 3.0);
  }
}

TEST(SimulatedCalibration, WithWheelSlipTheStatedUncertaintyCoversTheTruth) {
  // 0.5 % slip noise per wheel and period on top of the IMU's noise and drift, eight seeds:
  // the estimate scatters more, and says so.
  int within_2_sigma = 0;
  int count = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const scenario::Scenario s = paper_path(1.03, 1.0, 1.0, 0.005, seed);
    const Calibrated c = calibrate(s);
    EXPECT_GT(c.estimate.noise_scale[static_cast<int>(EquationGroup::kLegYaw)], 2.0) << seed;
    for (const double off : sigmas_off(c, s)) {
      EXPECT_LT(std::abs(off), 3.0) << seed;
      within_2_sigma += std::abs(off) < 2.0 ? 1 : 0;
      ++count;
    }
  }
  EXPECT_GE(within_2_sigma, count * 8 / 10);
}

TEST(SimulatedCalibration, TheTapeIsAHandMeasurementNotTheTruth) {
  const scenario::Scenario s = paper_path(1.03, 1.0, 1.0);
  const SimulatedCalibration run = run_simulated_calibration(s, {}, {});
  ASSERT_EQ(run.measured_leg_lengths_m.size(), 4u);
  int differ = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double error = run.measured_leg_lengths_m[i] - run.true_leg_lengths_m[i];
    EXPECT_LT(std::abs(error), 4 * 0.002 + 0.0005);  // 4 sigma, and the millimetre scale
    // Read to the millimetre.
    EXPECT_NEAR(run.measured_leg_lengths_m[i] * 1e3,
                std::round(run.measured_leg_lengths_m[i] * 1e3), 1e-6);
    differ += std::abs(error) > 1e-9 ? 1 : 0;
  }
  EXPECT_GT(differ, 0);
  // The same seed, the same run: the tape's readings repeat.
  const SimulatedCalibration again = run_simulated_calibration(s, {}, {});
  EXPECT_EQ(again.measured_leg_lengths_m, run.measured_leg_lengths_m);
  // The run takes its plan's time, to the control period.
  EXPECT_NEAR(run.duration_s, plan_duration_s(make_plan({})), 0.011);
}

TEST(SimulatedCalibration, TheIdealPlantGivesTheRobotAsBuilt) {
  scenario::Scenario s = paper_path(1.0, 1.0, 1.0);
  s.plant = scenario::PlantKind::kIdeal;
  const Calibrated c = calibrate(s);
  // An exact IMU: the ratio of the radii and the drift come out exact; the scale is the
  // tape's (2 mm on 2 m legs).
  const double ratio = c.estimate.value[P::kRightRadius] / c.estimate.value[P::kLeftRadius];
  EXPECT_NEAR(ratio, 1.0, 1e-5);
  EXPECT_NEAR(c.estimate.value[P::kYawDrift], 0.0, 1e-6);
  for (const double off : sigmas_off(c, s)) {
    EXPECT_LT(std::abs(off), 3.0);
  }
}

}  // namespace
}  // namespace ddmr::calibration
