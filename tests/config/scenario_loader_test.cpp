#include "ddmr/config/scenario_loader.hpp"

#include <gtest/gtest.h>

#include <string>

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

TEST(ScenarioLoader, PaperYamlHoldsTablesIAndII) {
  const sim::Scenario s = load_scenario(DDMR_SOURCE_DIR "/config/paper.yaml");
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_radius_m, 0.0475);
  EXPECT_DOUBLE_EQ(s.robot.geometry.wheel_separation_m, 0.3);
  ASSERT_EQ(s.trajectory.points.size(), 14u);
  EXPECT_EQ(s.trajectory.points[6], Eigen::Vector2d(1.2, 3.0));  // A7
  EXPECT_EQ(s.trajectory.points[12], s.trajectory.points[13]);   // A13 = A14
  EXPECT_DOUBLE_EQ(s.controller.variable_pid.x.b1, 1550.0);
  EXPECT_DOUBLE_EQ(s.controller.variable_pid.theta.c2, 144.0);
  EXPECT_DOUBLE_EQ(s.profile.limits.v_max_m_s, 0.3);
  EXPECT_EQ(s.plant, sim::PlantKind::kIdeal);
  EXPECT_DOUBLE_EQ(s.sim.rate_hz, 1000.0);
}

TEST(ScenarioLoader, DefaultsFillOptionalSections) {
  const sim::Scenario s = parse_scenario(kMinimal, "min.yaml");
  EXPECT_EQ(s.controller.kind, "variable_pid");
  EXPECT_DOUBLE_EQ(s.controller.variable_pid.y.a2, 100.0);
  EXPECT_EQ(s.trajectory.degree, 3);
}

TEST(ScenarioLoader, UnknownKeyNamesFileLineColumnAndKey) {
  EXPECT_EQ(error_of(kMinimal + "sim:\n  rate_hz: 100\n  rate: 5\n"),
            "test.yaml:8:3: sim.rate: unknown key");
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

TEST(ScenarioLoader, WrongTypeAndOutOfRange) {
  EXPECT_EQ(error_of(kMinimal + "sim:\n  rate_hz: fast\n"),
            "test.yaml:7:12: sim.rate_hz: expected a finite number, got 'fast'");
  EXPECT_EQ(error_of(kMinimal + "sim:\n  rate_hz: 0\n"),
            "test.yaml:7:12: sim.rate_hz: value 0 is out of range [1, 100000]");
  EXPECT_EQ(error_of(kMinimal + "controller:\n  kind: lqr\n"),
            "test.yaml:7:9: controller.kind: 'lqr' is not one of: variable_pid, fixed_pid, "
            "kanayama, feedforward");
  EXPECT_EQ(error_of("robot:\n  wheel_radius_m: 0.05\n  wheel_separation_m: 0.3\n"
                     "trajectory:\n  points: [[0, 0], [1], [2, 2]]\n"),
            "test.yaml:5:20: trajectory.points[1]: expected a pair of finite numbers [x, y] in "
            "metres");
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

}  // namespace
}  // namespace ddmr::config
