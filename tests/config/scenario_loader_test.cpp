#include "ddmr/config/scenario_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace ddmr::config {
namespace {

const std::string kMinimal =
    "robot:\n"
    "  wheel_radius_m: 0.0475\n"
    "  wheel_separation_m: 0.3\n"
    "trajectory:\n"
    "  points: [[0, 0], [1, 0], [1, 1], [2, 1]]\n";

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_scenario(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

/// A minimal file whose robot section has one more line, `line` (line 4, from column 3).
std::string robot_with(const std::string& line) {
  return "robot:\n  wheel_radius_m: 0.0475\n  wheel_separation_m: 0.3\n  " + line +
         "\ntrajectory:\n  points: [[0, 0], [1, 0], [1, 1], [2, 1]]\n";
}

TEST(ScenarioLoader, PaperYamlHoldsTablesIAndII) {
  const scenario::Scenario s = load_scenario(DDMR_SOURCE_DIR "/config/paper.yaml");
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_radius_m, 0.0475);
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_separation_m, 0.3);
  ASSERT_EQ(s.trajectory.points.size(), 14u);
  EXPECT_EQ(s.trajectory.points[6], Eigen::Vector2d(1.2, 3.0));  // A7
  EXPECT_EQ(s.trajectory.points[12], s.trajectory.points[13]);   // A13 = A14
  EXPECT_DOUBLE_EQ(s.controller.value("variable_pid.x.b1"), 1550.0);
  EXPECT_DOUBLE_EQ(s.controller.value("variable_pid.theta.c2"), 144.0);
  EXPECT_DOUBLE_EQ(s.profile.limits.v_max_m_s, 0.3);
  EXPECT_EQ(s.plant, scenario::PlantKind::kIdeal);
  EXPECT_DOUBLE_EQ(s.control_rate_hz, 1000.0);
}

TEST(ScenarioLoader, DefaultsFillOptionalSections) {
  const scenario::Scenario s = parse_scenario(kMinimal, "min.yaml");
  EXPECT_EQ(s.controller.kind, "variable_pid");
  EXPECT_DOUBLE_EQ(s.controller.value("variable_pid.y.a2"), 100.0);
  EXPECT_EQ(s.trajectory.degree, 3);
}

TEST(ScenarioLoader, UnknownKeyNamesFileLineColumnAndKey) {
  EXPECT_EQ(error_of(kMinimal + "sim:\n  settle_s: 1\n  rate: 5\n"),
            "test.yaml:8:3: sim.rate: unknown key");
}

TEST(ScenarioLoader, TheOldRateKeysAreRejectedWithTheNewName) {
  // One control rate for ddmr sim and ddmr run: sim.rate_hz and run.rate_hz are gone.
  const std::string hint =
      ": moved: the control rate is the top-level key control_rate_hz, one for ddmr sim and "
      "ddmr run alike";
  EXPECT_EQ(error_of(kMinimal + "sim:\n  rate_hz: 1000\n"), "test.yaml:7:12: sim.rate_hz" + hint);
  EXPECT_EQ(error_of(kMinimal + "run:\n  rate_hz: 100\n"), "test.yaml:7:12: run.rate_hz" + hint);
  EXPECT_DOUBLE_EQ(parse_scenario(kMinimal + "control_rate_hz: 250\n", "t.yaml").control_rate_hz,
                   250.0);
}

TEST(ScenarioLoader, MissingKey) {
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\ntrajectory:\n  points: [[0,0],[1,1]]\n"),
            "test.yaml:2:3: robot.wheel_separation_m: missing required key");
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 0.3\n"),
            "test.yaml:1:1: trajectory: missing section");
}

TEST(ScenarioLoader, DuplicateKeyIsAnErrorThoughYamlCppAcceptsIt) {
  EXPECT_EQ(error_of(kMinimal + "controller:\n  kind: kanayama\n  kind: fixed_pid\n"),
            "test.yaml:8:3: controller.kind: duplicate key");
}

// An error echoes a few dozen bytes of a value or key, so that its reason stays on the line
// whatever the file holds (the command escapes the whole line where it prints it).
TEST(ScenarioLoader, EchoedValuesAndKeysAreCutSoTheReasonStays) {
  const std::string huge(4096, 'z');
  EXPECT_EQ(error_of(kMinimal + "control_rate_hz: " + huge + "\n"),
            "test.yaml:6:18: control_rate_hz: expected a finite number, got '" +
                std::string(64, 'z') + "...'");
  EXPECT_EQ(error_of(kMinimal + "controller:\n  kind: " + huge + "\n"),
            "test.yaml:7:9: controller.kind: '" + std::string(64, 'z') +
                "...' is not one of: variable_pid, fixed_pid, kanayama, feedforward");
  EXPECT_EQ(error_of(kMinimal + std::string(1000, 'z') + ": 1\n"),  // YAML: keys < 1 KiB
            "test.yaml:6:1: " + std::string(128, 'z') + "...: unknown key");
}

TEST(ScenarioLoader, WrongTypeAndOutOfRange) {
  EXPECT_EQ(error_of(kMinimal + "control_rate_hz: fast\n"),
            "test.yaml:6:18: control_rate_hz: expected a finite number, got 'fast'");
  EXPECT_EQ(error_of(kMinimal + "control_rate_hz: 0\n"),
            "test.yaml:6:18: control_rate_hz: value 0 is out of range [1, 100000]");
  EXPECT_EQ(error_of(kMinimal + "controller:\n  kind: lqr\n"),
            "test.yaml:7:9: controller.kind: 'lqr' is not one of: variable_pid, fixed_pid, "
            "kanayama, feedforward");
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 0.3\n"
                     "trajectory:\n  points: [[0, 0], [1], [2, 2]]\n"),
            "test.yaml:5:20: trajectory.points[1]: expected a pair of finite numbers [x, y] in "
            "metres, each |v| <= 1e4");
  EXPECT_EQ(error_of(kMinimal + "trajectory2: {}\n"), "test.yaml:6:1: trajectory2: unknown key");
}

TEST(ScenarioLoader, SyntaxErrorAndMissingFile) {
  const std::string e = error_of("robot: [\n");
  EXPECT_EQ(e.rfind("test.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  try {
    (void)load_scenario("/nonexistent/ddmr.yaml");
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_STREQ(err.what(),
                 "/nonexistent/ddmr.yaml: cannot open config file: No such file or directory");
  }
}

TEST(ScenarioLoader, EveryShippedConfigLoads) {
  std::vector<std::filesystem::path> files;
  for (const char* dir : {"/config", "/config/tuned", "/tests/data"}) {
    for (const auto& e : std::filesystem::directory_iterator(std::string(DDMR_SOURCE_DIR) + dir)) {
      if (e.is_regular_file() && e.path().extension() == ".yaml") {
        files.push_back(e.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 10u);
  for (const auto& f : files) {
    EXPECT_NO_THROW((void)load_scenario(f.string())) << f;
  }
}

TEST(ScenarioLoader, EncoderCountsPerRevIsAWholeNumberOfCountsUpTo1e7) {
  EXPECT_DOUBLE_EQ(parse_scenario(kMinimal, "t.yaml").robot.encoder_counts_per_rev, 28000.0);
  EXPECT_DOUBLE_EQ(parse_scenario(robot_with("encoder_counts_per_rev: 2.8e4"), "t.yaml")
                       .robot.encoder_counts_per_rev,
                   28000.0);
  EXPECT_DOUBLE_EQ(parse_scenario(robot_with("encoder_counts_per_rev: 1"), "t.yaml")
                       .robot.encoder_counts_per_rev,
                   1.0);
  EXPECT_DOUBLE_EQ(parse_scenario(robot_with("encoder_counts_per_rev: 10000000"), "t.yaml")
                       .robot.encoder_counts_per_rev,
                   1e7);
  EXPECT_EQ(error_of(robot_with("encoder_counts_per_rev: 0.5")),
            "test.yaml:4:27: robot.encoder_counts_per_rev: expected a whole number of counts >= "
            "1, got 0.5");
  EXPECT_EQ(error_of(robot_with("encoder_counts_per_rev: 2048.5")),
            "test.yaml:4:27: robot.encoder_counts_per_rev: expected a whole number of counts >= "
            "1, got 2048.5");
  EXPECT_EQ(error_of(robot_with("encoder_counts_per_rev: 0")),
            "test.yaml:4:27: robot.encoder_counts_per_rev: expected a whole number of counts >= "
            "1, got 0");
  EXPECT_EQ(error_of(robot_with("encoder_counts_per_rev: 1e300")),
            "test.yaml:4:27: robot.encoder_counts_per_rev: value 1e+300 is above 1e+07: no wheel "
            "encoder resolves that finely (a 20-bit encoder behind a 10:1 gearbox gives about "
            "1e7); check the units");
}

TEST(ScenarioLoader, WheelAccelerationIsPositiveAndAtMost1000RadS2) {
  EXPECT_DOUBLE_EQ(parse_scenario(robot_with("wheel_accel_max_rad_s2: 1000"), "t.yaml")
                       .robot.wheel_accel_max_rad_s2,
                   1000.0);
  EXPECT_EQ(error_of(robot_with("wheel_accel_max_rad_s2: 1e6")),
            "test.yaml:4:27: robot.wheel_accel_max_rad_s2: value 1e+06 is above 1000: a wheel "
            "motor at full duty from rest reaches about 750 rad/s^2 (30 rad/s no-load, 40 ms "
            "time constant)");
  EXPECT_EQ(error_of(robot_with("wheel_accel_max_rad_s2: 0")),
            "test.yaml:4:27: robot.wheel_accel_max_rad_s2: value 0 is out of range (0, inf]");
}

TEST(ScenarioLoader, ProfileAccelerationsAreWithinTraction) {
  EXPECT_DOUBLE_EQ(
      parse_scenario(kMinimal + "profile:\n  a_max_m_s2: 50\n", "t.yaml").profile.limits.a_max_m_s2,
      50.0);
  EXPECT_EQ(error_of(kMinimal + "profile:\n  a_max_m_s2: 500\n"),
            "test.yaml:7:15: profile.a_max_m_s2: value 500 is above 50: tyre friction carries at "
            "most about 1.5 g (15 m/s^2); check the units");
  EXPECT_EQ(error_of(kMinimal + "profile:\n  a_lat_max_m_s2: 1000\n"),
            "test.yaml:7:19: profile.a_lat_max_m_s2: value 1000 is above 50: tyre friction "
            "carries at most about 1.5 g (15 m/s^2); check the units");
}

TEST(ScenarioLoader, WheelSpeedMaxIsWithinWhatFullPwmGives) {
  EXPECT_DOUBLE_EQ(
      parse_scenario(robot_with("wheel_speed_max_rad_s: 30"), "t.yaml").robot.wheel_speed_max_rad_s,
      30.0);
  EXPECT_EQ(error_of(robot_with("wheel_speed_max_rad_s: 31")),
            "test.yaml:4:26: robot.wheel_speed_max_rad_s: value 31 is above 30: full PWM gives "
            "about 30 rad/s at the wheel (the firmware's feed-forward is 1/30 duty per rad/s), so "
            "the board could not follow faster commands");
}

TEST(ScenarioLoader, PredictionIsReadAndExclusiveWithTheFeedForwardLead) {
  const scenario::Scenario s =
      parse_scenario(kMinimal +
                         "controller:\n  prediction:\n    latency_s: 0.02\n"
                         "    motor_time_constant_s: 0.05\n",
                     "test.yaml");
  EXPECT_DOUBLE_EQ(s.tracking.prediction.latency_s, 0.02);
  EXPECT_DOUBLE_EQ(s.tracking.prediction.motor_time_constant_s, 0.05);
  EXPECT_FALSE(parse_scenario(kMinimal, "test.yaml").tracking.prediction.enabled());
  EXPECT_EQ(error_of(kMinimal + "controller:\n  prediction:\n    latency_s: 0.6\n"),
            "test.yaml:8:16: controller.prediction.latency_s: value 0.6 is out of range [0, 0.5]");
  EXPECT_EQ(error_of(kMinimal + "controller:\n  prediction:\n    lag_s: 0.05\n"),
            "test.yaml:8:5: controller.prediction.lag_s: unknown key");
  EXPECT_EQ(error_of(kMinimal + "controller:\n  feedforward_lead_s: 0.05\n  prediction:\n"
                                "    latency_s: 0.01\n"),
            "test.yaml:9:5: controller.prediction: set either controller.feedforward_lead_s or "
            "controller.prediction, not both: each makes up for the same lag (docs/control.md, "
            "'Latency compensation')");
}

// Issue 26 item 4: a latency in periods follows the control rate, from the file or a later
// --rate-hz (Scenario::set_control_rate_hz), so that it cannot be left a period off.
TEST(ScenarioLoader, PredictionLatencyInPeriodsFollowsTheControlRate) {
  scenario::Scenario s = parse_scenario(
      "control_rate_hz: 50\n" + kMinimal + "controller:\n  prediction:\n    latency_periods: 2\n",
      "test.yaml");
  EXPECT_DOUBLE_EQ(s.tracking.prediction.latency_s, 2.0 / 50.0);
  s.set_control_rate_hz(20.0);
  EXPECT_DOUBLE_EQ(s.tracking.prediction.latency_s, 2.0 / 20.0);
  scenario::Scenario in_s =
      parse_scenario(kMinimal + "controller:\n  prediction:\n    latency_s: 0.01\n", "test.yaml");
  in_s.set_control_rate_hz(20.0);  // seconds stay seconds (the simulation warns: simulation_test)
  EXPECT_DOUBLE_EQ(in_s.tracking.prediction.latency_s, 0.01);
  EXPECT_EQ(error_of(kMinimal +
                     "controller:\n  prediction:\n    latency_periods: 1\n    latency_s: 0.01\n"),
            "test.yaml:8:5: controller.prediction: set either "
            "controller.prediction.latency_periods or latency_s, not both: latency_periods "
            "keeps the prediction true at any control rate");
  EXPECT_EQ(
      error_of(kMinimal + "controller:\n  prediction:\n    latency_periods: 9\n"),
      "test.yaml:8:22: controller.prediction.latency_periods: value 9 is out of range [0, 8]");
  // In periods, still within latency_s's 0.5 s at the file's rate.
  EXPECT_EQ(error_of("control_rate_hz: 10\n" + kMinimal +
                     "controller:\n  prediction:\n    latency_periods: 8\n"),
            "test.yaml:9:22: controller.prediction.latency_periods: "
            "controller.prediction.latency_periods 8 at 10 Hz would predict 0.8 s ahead; at "
            "most 0.5 s");
}

TEST(ScenarioLoader, PredictionLatencyAutoStartsAtOnePeriodAtAnyRate) {
  scenario::Scenario s = parse_scenario(
      "control_rate_hz: 50\n" + kMinimal + "controller:\n  prediction:\n    latency_s: auto\n",
      "test.yaml");
  EXPECT_TRUE(s.prediction_latency_auto);
  EXPECT_DOUBLE_EQ(s.tracking.prediction.latency_s, 1.0 / 50.0);
  s.set_control_rate_hz(20.0);
  EXPECT_DOUBLE_EQ(s.tracking.prediction.latency_s, 1.0 / 20.0);
  EXPECT_FALSE(parse_scenario(kMinimal, "test.yaml").prediction_latency_auto);
  EXPECT_EQ(error_of(kMinimal +
                     "controller:\n  prediction:\n    latency_periods: 1\n    latency_s: auto\n"),
            "test.yaml:8:5: controller.prediction: set either "
            "controller.prediction.latency_periods or latency_s, not both: latency_periods "
            "keeps the prediction true at any control rate");
  EXPECT_EQ(
      error_of(kMinimal + "controller:\n  prediction:\n    latency_s: automatic\n"),
      "test.yaml:8:16: controller.prediction.latency_s: expected a number of seconds or auto, got "
      "'automatic'");
}

TEST(ScenarioLoader, TheEstimatorsKindAndTheFiltersNoises) {
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").estimator.kind,
            estimation::EstimatorConfig::Kind::kComplementary);
  const scenario::Scenario s =
      parse_scenario(kMinimal +
                         "estimator:\n  kind: filter\n  filter:\n    wheel_asymmetry_prior: 0.01\n"
                         "    imu_yaw_noise_rad: 0.004\n",
                     "t.yaml");
  EXPECT_EQ(s.estimator.kind, estimation::EstimatorConfig::Kind::kFilter);
  EXPECT_DOUBLE_EQ(s.estimator.filter.wheel_asymmetry_prior, 0.01);
  EXPECT_DOUBLE_EQ(s.estimator.filter.imu_yaw_noise_rad, 0.004);
  EXPECT_DOUBLE_EQ(s.estimator.filter.yaw_drift_prior_rad_s, 0.0005);  // the default
  EXPECT_EQ(error_of(kMinimal + "estimator:\n  filter:\n    imu_yaw_noise_rad: 0\n"),
            "test.yaml:8:24: estimator.filter.imu_yaw_noise_rad: value 0 is out of range (0, 1]");
  EXPECT_EQ(error_of(kMinimal + "estimator:\n  kind: kalman\n"),
            "test.yaml:7:9: estimator.kind: 'kalman' is not one of: complementary, filter");
}

TEST(ScenarioLoader, TheRestTheGyroAndTheEstimateHealthChecks) {
  const scenario::Scenario s = parse_scenario(
      kMinimal +
          "estimator:\n  kind: filter\n  rest_s: 15\n  filter:\n    gyro_rate_noise_rad_s: 0.02\n"
          "  health:\n    yaw_gate_nis: 25\n    lost_position_m: 1.0\n",
      "t.yaml");
  EXPECT_DOUBLE_EQ(s.estimator.rest_s, 15.0);
  EXPECT_DOUBLE_EQ(s.estimator.filter.gyro_rate_noise_rad_s, 0.02);
  EXPECT_DOUBLE_EQ(s.estimator.health.yaw_gate_nis, 25.0);
  EXPECT_DOUBLE_EQ(s.estimator.health.lost_position_m, 1.0);
  EXPECT_DOUBLE_EQ(s.estimator.health.recover_s, 1.0);  // the default
  EXPECT_EQ(error_of(kMinimal + "estimator:\n  rest_s: 61\n"),
            "test.yaml:7:11: estimator.rest_s: value 61 is out of range [0, 60]");
  EXPECT_EQ(error_of(kMinimal + "estimator:\n  health:\n    lost_position_m: 0\n"),
            "test.yaml:8:22: estimator.health.lost_position_m: value 0 is out of range (0, 1000]");
  EXPECT_EQ(error_of(kMinimal + "estimator:\n  health:\n    gate: 3\n"),
            "test.yaml:8:5: estimator.health.gate: unknown key");
}

TEST(ScenarioLoader, CalibratedGeometryOverridesTheBuiltOneForControlOnly) {
  const scenario::Scenario plain = parse_scenario(kMinimal, "t.yaml");
  EXPECT_FALSE(plain.robot.calibrated.has_value());
  const scenario::Scenario s = parse_scenario(
      robot_with("calibrated:\n    wheel_radius_left_m: 0.0489\n    wheel_separation_m: 0.294"),
      "t.yaml");
  ASSERT_TRUE(s.robot.calibrated.has_value());
  EXPECT_DOUBLE_EQ(s.robot.control_geometry().left_radius_m(), 0.0489);
  EXPECT_DOUBLE_EQ(s.robot.control_geometry().right_radius_m(), 0.0475);  // as built
  EXPECT_DOUBLE_EQ(s.robot.control_geometry().wheel_separation_m, 0.294);
  EXPECT_DOUBLE_EQ(s.robot.geometry.left_radius_m(), 0.0475);
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_separation_m, 0.3);
  EXPECT_EQ(error_of(robot_with("calibrated:\n    wheel_radius_left_m: 0.475")),
            "test.yaml:5:26: robot.calibrated.wheel_radius_left_m: value 0.475 is outside "
            "0.0316667 .. 0.07125 (robot.wheel_radius_m / 1.5 .. x 1.5): not a calibration of "
            "this robot; check the units and the as-built value");
  EXPECT_EQ(error_of(robot_with("calibrated:\n    wheel_separation_m: 0.1")),
            "test.yaml:5:25: robot.calibrated.wheel_separation_m: value 0.1 is outside 0.2 .. 0.45 "
            "(robot.wheel_separation_m / 1.5 .. x 1.5): not a calibration of this robot; check "
            "the units and the as-built value");
  EXPECT_EQ(error_of(robot_with("calibrated:\n    wheel_radius_m: 0.05")),
            "test.yaml:5:5: robot.calibrated.wheel_radius_m: unknown key");
}

TEST(ScenarioLoader, PlantSeparationScaleIsWithinHalfAndOneAndAHalf) {
  EXPECT_DOUBLE_EQ(parse_scenario(kMinimal + "plant:\n  wheel_separation_scale: 0.98\n", "t.yaml")
                       .realistic.wheel_separation_scale,
                   0.98);
  EXPECT_DOUBLE_EQ(parse_scenario(kMinimal, "t.yaml").realistic.wheel_separation_scale, 1.0);
  const std::string e = error_of(kMinimal + "plant:\n  wheel_separation_scale: 2\n");
  EXPECT_EQ(e.rfind("test.yaml:7:27: plant.wheel_separation_scale: ", 0), 0u) << e;
}

TEST(ScenarioLoader, LinkDegradedIsBelowLinkTimeout) {
  EXPECT_EQ(error_of(kMinimal + "run:\n  link_timeout_s: 0.25\n  link_degraded_s: 0.3\n"),
            "test.yaml:8:20: run.link_degraded_s: run.link_degraded_s (0.3 s) must be below "
            "run.link_timeout_s (0.25 s): the link would be lost before it is ever degraded");
  // Only the timeout written: the error points at it.
  EXPECT_EQ(error_of(kMinimal + "run:\n  link_timeout_s: 0.05\n"),
            "test.yaml:7:19: run.link_timeout_s: run.link_degraded_s (0.05 s) must be below "
            "run.link_timeout_s (0.05 s): the link would be lost before it is ever degraded");
}

TEST(ScenarioLoader, LinkLatencyIsBelowLinkDegraded) {
  EXPECT_EQ(error_of(kMinimal + "hal:\n  simulated:\n    link_latency_s: 0.3\n"),
            "test.yaml:8:21: hal.simulated.link_latency_s: the one-way "
            "hal.simulated.link_latency_s (0.3 s) must be below run.link_degraded_s (0.05 s): "
            "every report would arrive too old for a non-zero command, and the robot would "
            "never move");
  EXPECT_EQ(error_of(kMinimal + "run:\n  link_timeout_s: 0.1\n  link_degraded_s: 0.02\n" +
                     "hal:\n  simulated:\n    link_latency_s: 0.02\n"),
            "test.yaml:11:21: hal.simulated.link_latency_s: the one-way "
            "hal.simulated.link_latency_s (0.02 s) must be below run.link_degraded_s (0.02 s): "
            "every report would arrive too old for a non-zero command, and the robot would "
            "never move");
  EXPECT_NO_THROW(
      (void)parse_scenario(kMinimal + "run:\n  link_timeout_s: 0.1\n  link_degraded_s: 0.02\n" +
                               "hal:\n  simulated:\n    link_latency_s: 0.019\n",
                           "t.yaml"));
  // The simulated section is not used by the serial backend.
  EXPECT_NO_THROW((void)parse_scenario(
      kMinimal + "hal:\n  backend: serial\n  simulated:\n    link_latency_s: 0.5\n" +
          "  serial:\n    device: /dev/ttyACM0\n",
      "t.yaml"));
}

TEST(ScenarioLoader, SerialReportRateIsAWholeRateUpTo1kHz) {
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").hal.serial_report_rate_hz, 100);
  const scenario::Scenario s =
      parse_scenario(kMinimal + "hal:\n  backend: serial\n  serial:\n    device: /dev/ttyACM0\n" +
                         "    report_rate_hz: 250\n",
                     "t.yaml");
  EXPECT_EQ(s.hal.serial_report_rate_hz, 250);
  EXPECT_DOUBLE_EQ(s.hal.report_rate_hz, 200.0);  // the simulated board's, unchanged
  EXPECT_EQ(error_of(kMinimal + "hal:\n  serial:\n    report_rate_hz: 0\n"),
            "test.yaml:8:21: hal.serial.report_rate_hz: value 0 is out of range [1, 1000]");
  EXPECT_EQ(error_of(kMinimal + "hal:\n  serial:\n    report_rate_hz: 1001\n"),
            "test.yaml:8:21: hal.serial.report_rate_hz: value 1001 is out of range [1, 1000]");
  EXPECT_EQ(error_of(kMinimal + "hal:\n  serial:\n    report_rate_hz: 12.5\n"),
            "test.yaml:8:21: hal.serial.report_rate_hz: expected an integer, got '12.5'");
}

TEST(ScenarioLoader, ReportPeriodIsShorterThanLinkDegraded) {
  EXPECT_EQ(error_of(kMinimal + "hal:\n  backend: serial\n  serial:\n    device: /dev/ttyACM0\n" +
                     "    report_rate_hz: 10\n"),
            "test.yaml:10:21: hal.serial.report_rate_hz: a report every 0.1 s (10 Hz) must be "
            "more often than run.link_degraded_s (0.05 s): the link would look degraded between "
            "every two reports");
  EXPECT_EQ(error_of(kMinimal + "hal:\n  simulated:\n    report_rate_hz: 20\n"),
            "test.yaml:8:21: hal.simulated.report_rate_hz: a report every 0.05 s (20 Hz) must be "
            "more often than run.link_degraded_s (0.05 s): the link would look degraded between "
            "every two reports");
  // Only the threshold written: the error points at it (200 Hz simulated reports).
  EXPECT_EQ(error_of(kMinimal + "run:\n  link_degraded_s: 0.005\n"),
            "test.yaml:7:20: run.link_degraded_s: a report every 0.005 s (200 Hz) must be more "
            "often than run.link_degraded_s (0.005 s): the link would look degraded between "
            "every two reports");
  // Each backend is held to its own rate: 20 Hz simulated is fine for a serial run.
  EXPECT_NO_THROW((void)parse_scenario(
      kMinimal + "hal:\n  backend: serial\n  simulated:\n    report_rate_hz: 20\n" +
          "  serial:\n    device: /dev/ttyACM0\n",
      "t.yaml"));
  EXPECT_NO_THROW(
      (void)parse_scenario(kMinimal + "hal:\n  simulated:\n    report_rate_hz: 21\n", "t.yaml"));
}

TEST(ScenarioLoader, TheSensorCycleRunsAtTheSelectedBackendsReportRate) {
  using Cycle = scenario::RunConfig::Cycle;
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").run.cycle, Cycle::kTimer);
  EXPECT_EQ(error_of(kMinimal + "run:\n  cycle: gyro\n"),
            "test.yaml:7:10: run.cycle: 'gyro' is not one of: timer, sensor");
  // The simulated board reports at 200 Hz by default, the control rate is 100 Hz.
  EXPECT_EQ(error_of(kMinimal + "run:\n  cycle: sensor\n"),
            "test.yaml:7:10: run.cycle: control_rate_hz (100 Hz) must equal "
            "hal.simulated.report_rate_hz (200 Hz) with run.cycle: sensor: each report releases "
            "one control cycle");
  const scenario::Scenario sim =
      parse_scenario(kMinimal + "control_rate_hz: 200\nrun:\n  cycle: sensor\n", "t.yaml");
  EXPECT_EQ(sim.run.cycle, Cycle::kSensor);
  // The serial board's announced rate is the one that counts on a serial run (100 Hz by
  // default), whatever the simulated section says.
  const std::string serial = "hal:\n  backend: serial\n  serial:\n    device: /dev/ttyACM0\n";
  EXPECT_NO_THROW((void)parse_scenario(kMinimal + "run:\n  cycle: sensor\n" + serial, "t.yaml"));
  EXPECT_EQ(error_of(kMinimal + "control_rate_hz: 200\nrun:\n  cycle: sensor\n" + serial),
            "test.yaml:8:10: run.cycle: control_rate_hz (200 Hz) must equal "
            "hal.serial.report_rate_hz (100 Hz) with run.cycle: sensor: each report releases one "
            "control cycle");
  // The timer cycle takes any pair of rates.
  EXPECT_NO_THROW((void)parse_scenario(
      kMinimal + "control_rate_hz: 200\nrun:\n  cycle: timer\n" + serial, "t.yaml"));
}

TEST(ScenarioLoader, RobotIdFitsTheDdsKeyAndTheMonitorsOutput) {
  const std::string at_limit(255, 'r');
  EXPECT_EQ(parse_scenario(kMinimal + "telemetry:\n  robot_id: " + at_limit + "\n", "t.yaml")
                .telemetry.robot_id,
            at_limit);
  EXPECT_EQ(parse_scenario(kMinimal + "telemetry:\n  robot_id: ddmr-pi_2.a\n", "t.yaml")
                .telemetry.robot_id,
            "ddmr-pi_2.a");
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  robot_id: " + std::string(256, 'r') + "\n"),
            "test.yaml:7:13: telemetry.robot_id: 256 characters, at most 255: the DDS key (an "
            "IDL string) is bounded to 255 bytes in the generated code");
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  robot_id: robot 1\n"),
            "test.yaml:7:13: telemetry.robot_id: character 0x20 at 5: only letters, digits, '-', "
            "'_' and '.' are allowed");
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  robot_id: 'a,b'\n"),
            "test.yaml:7:13: telemetry.robot_id: character ',' at 1: only letters, digits, '-', "
            "'_' and '.' are allowed");
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  robot_id: \"a\\0b\"\n"),
            "test.yaml:7:13: telemetry.robot_id: character 0x0 at 1: only letters, digits, '-', "
            "'_' and '.' are allowed");
}

TEST(ScenarioLoader, TrajectoryOffsetIsAPairOfFiniteMetres) {
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").trajectory.offset_m, Eigen::Vector2d(0, 0));
  EXPECT_EQ(parse_scenario(kMinimal + "  offset_m: [2.5, -1]\n", "t.yaml").trajectory.offset_m,
            Eigen::Vector2d(2.5, -1));
  // The same bound as `ddmr run --offset-m`: one rule for the key and its override.
  EXPECT_EQ(
      parse_scenario(kMinimal + "  offset_m: [10000, -10000]\n", "t.yaml").trajectory.offset_m,
      Eigen::Vector2d(1e4, -1e4));
  for (const char* bad : {"[1]", "[1, 2, 3]", "[1, .nan]", "[x, 1]", "3", "[10000.5, 0]"}) {
    EXPECT_EQ(error_of(kMinimal + "  offset_m: " + bad + "\n"),
              "test.yaml:6:13: trajectory.offset_m: expected a pair of finite numbers [x, y] in "
              "metres, each |v| <= 1e4")
        << bad;
  }
}

TEST(ScenarioLoader, DiscoveryServerIsAnIpv4AndPortAndNotWithSecurity) {
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").telemetry.discovery_server, "");
  EXPECT_EQ(parse_scenario(kMinimal + "telemetry:\n  discovery_server: 10.0.0.2:11811\n", "t.yaml")
                .telemetry.discovery_server,
            "10.0.0.2:11811");
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  discovery_server: server:11811\n"),
            "test.yaml:7:21: telemetry.discovery_server: 'server:11811': the host must be a dotted "
            "IPv4 address (e.g. 127.0.0.1:11811)");
  EXPECT_EQ(error_of(kMinimal +
                     "telemetry:\n  discovery_server: 127.0.0.1:11811\n  security:\n    keystore: "
                     "keys\n    enclave: pi\n"),
            "test.yaml:7:21: telemetry.discovery_server: Fast DDS 2.9's Discovery Server cannot be "
            "combined with DDS Security (telemetry.security): use one or the other "
            "(docs/security.md)");
}

TEST(ScenarioLoader, OperatorHeartbeatIsOffByDefaultAndBounded) {
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").run.operator_heartbeat_s, 0.0);
  EXPECT_EQ(
      parse_scenario(kMinimal + "run:\n  operator_heartbeat_s: 0.5\n  unsecured_commands: all\n",
                     "t.yaml")
          .run.operator_heartbeat_s,
      0.5);
  const std::string e = error_of(kMinimal + "run:\n  operator_heartbeat_s: 61\n");
  EXPECT_EQ(e.rfind("test.yaml:7:25: run.operator_heartbeat_s: value 61 is out of range", 0), 0u)
      << e;
  EXPECT_NE(error_of(kMinimal + "run:\n  operator_heartbeat_s: -1\n").find("out of range"),
            std::string::npos);
}

TEST(ScenarioLoader, UnsecuredCommandsAreStopOnlyByDefault) {
  using U = scenario::RunConfig::UnsecuredCommands;
  EXPECT_EQ(parse_scenario(kMinimal, "t.yaml").run.unsecured_commands, U::kStopOnly);
  EXPECT_EQ(parse_scenario(kMinimal + "run:\n  unsecured_commands: stop_only\n", "t.yaml")
                .run.unsecured_commands,
            U::kStopOnly);
  EXPECT_EQ(parse_scenario(kMinimal + "run:\n  unsecured_commands: all\n", "t.yaml")
                .run.unsecured_commands,
            U::kAll);
  EXPECT_EQ(error_of(kMinimal + "run:\n  unsecured_commands: everything\n"),
            "test.yaml:7:23: run.unsecured_commands: 'everything' is not one of: stop_only, all");
  EXPECT_NE(
      error_of(kMinimal + "run:\n  unsecured_commands: [all]\n").find("run.unsecured_commands"),
      std::string::npos);
}

// The deadman counts only heartbeats the robot takes; stop_only takes none from an unsecured
// domain's senders, so such a run would never start: refused at the deadman's key, naming
// both, unless the domain is secured or the file says all.
TEST(ScenarioLoader, TheDeadmanOnAnUnsecuredDomainNeedsUnsecuredCommandsAll) {
  EXPECT_EQ(error_of(kMinimal + "run:\n  settle_s: 1\n  operator_heartbeat_s: 0.5\n"),
            "test.yaml:8:25: run.operator_heartbeat_s: the deadman would wait for ever: on an "
            "unsecured domain run.unsecured_commands: stop_only (the default) ignores every "
            "heartbeat; set telemetry.security, or run.unsecured_commands: all "
            "(docs/security.md)");
  EXPECT_EQ(
      error_of(kMinimal + "run:\n  operator_heartbeat_s: 0.5\n  unsecured_commands: stop_only\n")
          .rfind("test.yaml:7:25: run.operator_heartbeat_s: the deadman would wait", 0),
      0u);
  EXPECT_EQ(
      parse_scenario(kMinimal + "run:\n  operator_heartbeat_s: 0.5\n  unsecured_commands: all\n",
                     "t.yaml")
          .run.operator_heartbeat_s,
      0.5);
  EXPECT_EQ(parse_scenario(kMinimal + "run:\n  operator_heartbeat_s: 0.5\ntelemetry:\n  security:\n"
                                      "    keystore: keys\n    enclave: pi\n",
                           "t.yaml")
                .run.operator_heartbeat_s,
            0.5);
}

TEST(ScenarioLoader, DuplicateRobotIdRefusesByDefault) {
  // Refused when the robot is named; the default id only warns (every unnamed run shares it).
  EXPECT_FALSE(parse_scenario(kMinimal + "telemetry:\n  robot_id: pi\n", "t.yaml")
                   .telemetry.warn_on_duplicate_robot_id);
  EXPECT_TRUE(parse_scenario(kMinimal, "t.yaml").telemetry.warn_on_duplicate_robot_id);
  EXPECT_FALSE(parse_scenario(kMinimal + "telemetry:\n  duplicate_robot_id: refuse\n", "t.yaml")
                   .telemetry.warn_on_duplicate_robot_id);
  EXPECT_TRUE(parse_scenario(kMinimal + "telemetry:\n  robot_id: pi\n  duplicate_robot_id: warn\n",
                             "t.yaml")
                  .telemetry.warn_on_duplicate_robot_id);
  EXPECT_NE(error_of(kMinimal + "telemetry:\n  duplicate_robot_id: ignore\n")
                .find("telemetry.duplicate_robot_id"),
            std::string::npos);
}

TEST(ScenarioLoader, TelemetrySecurityNeedsAKeystoreAndAValidEnclave) {
  const scenario::Scenario s =
      parse_scenario(kMinimal + "telemetry:\n  security:\n    keystore: keys\n    enclave: pi-1\n",
                     "/etc/ddmr/robot.yaml");
  EXPECT_EQ(s.telemetry.keystore, "/etc/ddmr/keys");  // relative to the config file
  EXPECT_EQ(s.telemetry.enclave, "pi-1");
  EXPECT_TRUE(parse_scenario(kMinimal, "t.yaml").telemetry.keystore.empty());
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  security:\n    enclave: pi\n"),
            "test.yaml:8:5: telemetry.security.keystore: required: the keystore made by `ddmr "
            "keys create`");
  const std::string e =
      error_of(kMinimal + "telemetry:\n  security:\n    keystore: k\n    enclave: a/b\n");
  EXPECT_EQ(e.rfind("test.yaml:9:14: telemetry.security.enclave: enclave name 'a/b'", 0), 0u) << e;
  EXPECT_NE(error_of(kMinimal + "telemetry:\n  security:\n    keystore: k\n    enclave: pi\n" +
                     "    extra: 1\n")
                .find("security.extra"),
            std::string::npos);
}

// Issue 25 item 4: every number that sizes work is bounded, at its key, with the bound.
// A straight cubic through (0,0) .. (3,0): its length is 3 m and |C'(u)| = 3 on u in [0, 1],
// so a run along it at v lasts 3 / v s at least (the limited profile) or exactly (the paper
// profile, uniform in u).
const std::string kLine =
    "robot:\n"
    "  wheel_radius_m: 0.0475\n"
    "  wheel_separation_m: 0.3\n"
    "trajectory:\n"
    "  points: [[0, 0], [1, 0], [2, 0], [3, 0]]\n";

TEST(ScenarioLoaderBounds, ArcLengthGridNamesThePointsItWouldNeedAndTheLeastDs) {
  // 3 m / 1e-12 m = 3e12 points; 3 m / 5e5 points = 6e-6 m, above the 1e-6 m floor.
  EXPECT_EQ(error_of(kLine + "profile:\n  kind: limited\n  ds_m: 1e-12\n"),
            "test.yaml:8:9: profile.ds_m: 1e-12 would need 3e+12 grid points along the 3 m "
            "path; at least 6e-06");
  EXPECT_EQ(error_of(kLine + "profile:\n  kind: limited\n  ds_m: 1e-7\n  table_period_s: 0.1\n"),
            "test.yaml:8:9: profile.ds_m: 1e-07 would need 3e+07 grid points along the 3 m "
            "path; at least 6e-06");
  // Points far apart: 15000 m / 5e5 = 0.03 m.
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.0475\n  wheel_separation_m: 0.3\n"
                     "trajectory:\n  points: [[-7500, 0], [-2500, 0], [2500, 0], [7500, 0]]\n"
                     "profile:\n  kind: limited\n  v_max_m_s: 10\n  ds_m: 0.001\n"
                     "  table_period_s: 0.1\n"),
            "test.yaml:9:9: profile.ds_m: 0.001 would need 1.5e+07 grid points along the "
            "15000 m path; at least 0.03");
  // The paper profile has no arc-length grid.
  EXPECT_NO_THROW((void)parse_scenario(kLine + "profile:\n  kind: paper\n  ds_m: 1e-12\n", "t"));
}

TEST(ScenarioLoaderBounds, TableNamesTheSamplesItWouldNeedAndTheLeastPeriod) {
  // At least 3 m / 0.3 m/s = 10 s: 1e9 samples every 1e-8 s; 10 s / 1e6 = 1e-5 s.
  EXPECT_EQ(error_of(kLine + "profile:\n  kind: limited\n  table_period_s: 1e-8\n"),
            "test.yaml:8:19: profile.table_period_s: 1e-08 would need 1e+09 table samples (a run "
            "of at least 10 s at 0.3 m/s along 3 m); at least 1e-05");
  // The paper profile at 1e-9 m/s: exactly 3 / 1e-9 = 3e9 s, 3e12 samples at 1 ms.
  EXPECT_EQ(error_of(kLine + "profile:\n  kind: paper\n  v_max_m_s: 1e-9\n"),
            "test.yaml:8:14: profile.v_max_m_s: the reference table would need 3e+12 table "
            "samples (a run of 3e+09 s at 1e-09 m/s along 3 m), one every 0.001 s; at most "
            "1e+06: raise profile.v_max_m_s");
}

TEST(ScenarioLoaderBounds, PointsAreWithin10KmAndAtMost1000) {
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 0.3\n"
                     "trajectory:\n  points: [[0, 0], [1e300, 0], [2, 2]]\n"),
            "test.yaml:5:20: trajectory.points[1]: expected a pair of finite numbers [x, y] in "
            "metres, each |v| <= 1e4");
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 0.3\n"
                     "trajectory:\n  points: [[0, 0], [1, 1e7], [2, 2]]\n"),
            "test.yaml:5:20: trajectory.points[1]: expected a pair of finite numbers [x, y] in "
            "metres, each |v| <= 1e4");
  std::string many = "[[0, 0]";
  for (int i = 1; i <= 1000; ++i) {
    many += ", [" + std::to_string(i) + ", 0]";
  }
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 0.3\n"
                     "trajectory:\n  points: " +
                     many + "]\n"),
            "test.yaml:5:11: trajectory.points: 1001 points; at most 1000 (interpolation solves "
            "a dense system of one row per point)");
}

TEST(ScenarioLoaderBounds, WheelAccelerationReachesFullSpeedWithinAMinute) {
  // wheel_speed_max_rad_s 10 / 60 s = 0.166667 rad/s^2.
  EXPECT_EQ(error_of(robot_with("wheel_speed_max_rad_s: 10\n  wheel_accel_max_rad_s2: 1e-300")),
            "test.yaml:5:27: robot.wheel_accel_max_rad_s2: value 1e-300 is below 0.166667: the "
            "wheels would take 1e+301 s to reach wheel_speed_max_rad_s (10 rad/s); at least "
            "wheel_speed_max_rad_s / 60 s");
  EXPECT_NO_THROW((void)parse_scenario(
      robot_with("wheel_speed_max_rad_s: 10\n  wheel_accel_max_rad_s2: 0.2"), "t.yaml"));
}

TEST(ScenarioLoaderBounds, ASecondDocumentIsRefusedNotIgnored) {
  EXPECT_EQ(error_of(kMinimal + "---\nrobot: {}\n"),
            "test.yaml:7:1: (document 2): a second YAML document: a config is one document "
            "(remove the '---' and what follows it, or merge the two)");
  EXPECT_NO_THROW((void)parse_scenario("---\n" + kMinimal, "t.yaml"));
}

TEST(ScenarioLoaderBounds, AMisspeltKeystoreIsNamedAsTheUnknownKey) {
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  security:\n    keystor: /tmp/k\n"),
            "test.yaml:8:5: telemetry.security.keystor: unknown key");
}

TEST(ScenarioLoaderBounds, AnEmptyDiscoveryServerIsRefused) {
  EXPECT_EQ(error_of(kMinimal + "telemetry:\n  discovery_server: ''\n"),
            "test.yaml:7:21: telemetry.discovery_server: empty: give IPV4:PORT, or remove the key "
            "for simple discovery");
}

TEST(ScenarioLoaderBounds, OperatorHeartbeatIsOffOrAtLeastATenthOfASecond) {
  const std::string run = "run:\n  unsecured_commands: all\n  operator_heartbeat_s: ";
  EXPECT_EQ(error_of(kMinimal + run + "1e-9\n"),
            "test.yaml:8:25: run.operator_heartbeat_s: value 1e-09 s is shorter than any "
            "operator's heartbeats come (they cross DDS from a person's or a script's loop): the "
            "robot would only hold; at least 0.1 s, or 0 for no deadman");
  EXPECT_DOUBLE_EQ(parse_scenario(kMinimal + run + "0.1\n", "t").run.operator_heartbeat_s, 0.1);
  EXPECT_DOUBLE_EQ(parse_scenario(kMinimal + run + "0\n", "t").run.operator_heartbeat_s, 0.0);
}

TEST(ScenarioLoaderBounds, AWrittenStateRateIsAtMostTheControlRate) {
  EXPECT_EQ(error_of(kMinimal + "control_rate_hz: 100\ntelemetry:\n  state_rate_hz: 500\n"),
            "test.yaml:8:18: telemetry.state_rate_hz: 500 Hz is above control_rate_hz (100 Hz): "
            "a state is published at most once a control cycle; at most 100");
  // The default 50 Hz is a most: a 20 Hz loop publishes every cycle.
  EXPECT_NO_THROW((void)parse_scenario(kMinimal + "control_rate_hz: 20\n", "t.yaml"));
}

TEST(ScenarioLoaderBounds, UnitSlipsOfThePlantAndRobotAreRefused) {
  EXPECT_NE(error_of(kMinimal + "plant:\n  integration_step_s: 1e-300\n")
                .find("plant.integration_step_s: value 1e-300 is out of range [1e-05, 0.01]"),
            std::string::npos);
  EXPECT_NE(
      error_of(kMinimal + "plant:\n  imu_yaw_drift_rad_s: 1e300\n").find("out of range [-1, 1]"),
      std::string::npos);
  EXPECT_NE(error_of(kMinimal + "profile:\n  omega_max_rad_s: 1e300\n").find("(0, 100]"),
            std::string::npos);
  EXPECT_NE(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 1e-300\n"
                     "trajectory:\n  points: [[0, 0], [1, 0], [1, 1], [2, 1]]\n")
                .find("[0.01, 5]"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "telemetry:\n  state_rate_hz: 1e-300\n").find("[0.1, 1000]"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "run:\n  start_timeout_s: 1e-12\n").find("[0.1, 600]"),
            std::string::npos);
}

}  // namespace
}  // namespace ddmr::config
