#include "ddmr/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/controller_registry.hpp"

namespace ddmr::sim {
namespace {

using namespace ddmr::scenario;
using namespace ddmr::runlog;

constexpr double kDeg = std::numbers::pi / 180.0;

Scenario paper() {
  return config::load_scenario(DDMR_SOURCE_DIR "/config/paper.yaml");
}

// Paper, Table III: over the motion, e < 0.1114 mm... the largest entry is 0.1163 mm, and
// the heading error stays below 0.1163 deg. The issue asks for e_max <= 0.1114 mm and
// heading <= 0.1163 deg on the ideal plant at 1 kHz.
TEST(Simulation, ReproducesThePapersTableIIIClaim) {
  const SimulationResult r = run_simulation(paper());
  EXPECT_EQ(r.summary.controller, "variable_pid");
  EXPECT_EQ(r.summary.plant, "ideal");
  EXPECT_EQ(r.summary.rate_hz, 1000.0);
  EXPECT_LE(r.summary.e_max_m, 0.1114e-3);
  EXPECT_LE(r.summary.heading_err_max_rad, 0.1163 * kDeg);
  EXPECT_NEAR(r.summary.path_length_m, r.summary.reference_length_m, 1e-4);
  EXPECT_GT(r.summary.duration_s, 10.0);
}

struct Convergence {
  double e_max_m = 0.0;
  double tail_max_m = 0.0;  // over the last quarter of the motion
  double final_m = 0.0;
};

/// `sign`: controller.sign, "stable" or "paper_literal".
Convergence from_offset(const std::string& controller, const std::string& sign) {
  Scenario s = paper();
  s.controller.kind = controller;
  s.controller.choose("sign", sign);
  s.sim.initial_offset = {0.0, 0.1, 10.0 * kDeg};  // 0.1 m to the left, 10 deg
  Convergence c;
  double duration = 0.0;
  std::vector<std::pair<double, double>> errors;
  const SimulationResult r = run_simulation(
      s, [&](const StepRecord& rec) { errors.emplace_back(rec.t_s, rec.position_error_m); });
  duration = r.summary.duration_s;
  for (const auto& [t, e] : errors) {
    if (!std::isfinite(e)) {
      c.e_max_m = INFINITY;
      continue;
    }
    c.e_max_m = std::max(c.e_max_m, e);
    if (t >= 0.75 * duration && t <= duration) {
      c.tail_max_m = std::max(c.tail_max_m, e);
    }
  }
  c.final_m = r.summary.final_error_m;
  return c;
}

TEST(Simulation, VariablePidConvergesFromAnOffset) {
  const Convergence c = from_offset("variable_pid", "stable");
  EXPECT_LT(c.e_max_m, 0.11);     // never much worse than the 0.1 m start
  EXPECT_LT(c.tail_max_m, 1e-4);  // and gone well before the end
  EXPECT_LT(c.final_m, 1e-4);
}

TEST(Simulation, KanayamaConvergesFromAnOffset) {
  const Convergence c = from_offset("kanayama", "stable");
  EXPECT_LT(c.e_max_m, 0.11);
  EXPECT_LT(c.tail_max_m, 1e-3);
  EXPECT_LT(c.final_m, 1e-3);
}

// The paper's u = [V_d - V_G, theta-dot_d - theta-dot] read literally puts +K on the
// error's own derivative: the same offset grows instead of shrinking.
TEST(Simulation, PaperLiteralSignDiverges) {
  const Convergence c = from_offset("variable_pid", "paper_literal");
  EXPECT_GT(c.e_max_m, 1.0);  // ten times the initial offset
}

TEST(Simulation, RealisticPlantRunsRepeatForASeed) {
  Scenario s = paper();
  s.plant = PlantKind::kRealistic;
  s.control_rate_hz = 100.0;
  s.controller.kind = "kanayama";
  const RunSummary a = run_simulation(s).summary;
  const RunSummary b = run_simulation(s).summary;
  EXPECT_EQ(a.e_max_m, b.e_max_m);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  s.realistic.seed = 7;
  const RunSummary c = run_simulation(s).summary;
  EXPECT_NE(a.e_max_m, c.e_max_m);
  EXPECT_EQ(a.plant, "realistic");
}

// Issue 26 item 4: a prediction across another latency than the simulated plant's is a
// warning from half a period off; the same latency in periods at any rate is none.
TEST(Simulation, APredictionOffThePlantsLatencyIsAWarning) {
  Scenario s = paper();
  s.plant = PlantKind::kRealistic;
  s.realistic.command_latency_steps = 1;
  s.tracking.prediction.latency_s = 0.01;  // one period at 100 Hz
  s.set_control_rate_hz(100.0);
  auto warned = [](const SimulationResult& r) {
    return std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
      return w.find("controller.prediction.latency_s") != std::string::npos;
    });
  };
  EXPECT_FALSE(warned(run_simulation(s)));
  s.set_control_rate_hz(20.0);  // 10 ms against one period of 50 ms: 0.8 periods off
  EXPECT_TRUE(warned(run_simulation(s)));
  s.prediction_latency_periods = 1;
  s.set_control_rate_hz(20.0);
  EXPECT_FALSE(warned(run_simulation(s)));
  s.realistic.command_latency_steps = 3;  // the plant's latency changed, the prediction not
  EXPECT_TRUE(warned(run_simulation(s)));
}

// latency_s: auto in the simulator: what ddmr run would measure, the plant's latency, which the
// simulator knows: the same run as the prediction matched by hand, and no warning.
TEST(Simulation, AutoPredictionTakesThePlantsLatency) {
  Scenario s = paper();
  s.plant = PlantKind::kRealistic;
  s.realistic.command_latency_steps = 3;
  s.tracking.prediction.motor_time_constant_s = 0.05;
  s.prediction_latency_periods = 3;
  s.set_control_rate_hz(100.0);
  const SimulationResult matched = run_simulation(s);
  s.prediction_latency_periods = 1;  // auto's first guess, which the simulator replaces
  s.prediction_latency_auto = true;
  s.set_control_rate_hz(100.0);
  const SimulationResult automatic = run_simulation(s);
  EXPECT_EQ(automatic.summary.e_max_m, matched.summary.e_max_m);
  EXPECT_EQ(automatic.summary.saturated_steps, matched.summary.saturated_steps);
  for (const std::string& w : automatic.warnings) {
    EXPECT_EQ(w.find("latency_s"), std::string::npos) << w;
  }
}

// auto on the ideal plant, which has no latency: no prediction ahead, the same run as
// latency 0 (not auto's first guess of a period).
TEST(Simulation, AutoPredictionOnTheIdealPlantIsNone) {
  Scenario s = paper();
  s.tracking.prediction.motor_time_constant_s = 0.05;
  s.tracking.prediction.latency_s = 0.0;
  const SimulationResult none = run_simulation(s);
  s.prediction_latency_periods = 1;
  s.prediction_latency_auto = true;
  s.set_control_rate_hz(s.control_rate_hz);
  const SimulationResult automatic = run_simulation(s);
  EXPECT_EQ(automatic.summary.e_max_m, none.summary.e_max_m);
}

// The lead is the tracking step's (Scenario::tracking), whichever controller runs.
TEST(Simulation, FeedforwardLeadShapesTheReferenceOfEveryController) {
  for (const std::string controller : {"kanayama", "feedforward"}) {
    Scenario s = paper();
    s.plant = PlantKind::kRealistic;
    s.control_rate_hz = 100.0;
    s.controller.kind = controller;
    const RunSummary without = run_simulation(s).summary;
    s.tracking.feedforward_lead_s = 0.05;
    const RunSummary with = run_simulation(s).summary;
    EXPECT_NE(without.e_max_m, with.e_max_m) << controller;
  }
}

TEST(Simulation, EveryControllerPlantAndProfileGivesFiniteResults) {
  for (const auto& controller : control::controller_kinds()) {
    for (auto plant : {PlantKind::kIdeal, PlantKind::kRealistic}) {
      for (auto profile : {ProfileConfig::Kind::kPaper, ProfileConfig::Kind::kLimited}) {
        Scenario s = paper();
        s.controller.kind = controller;
        s.plant = plant;
        s.profile.kind = profile;
        s.control_rate_hz = 100.0;
        const RunSummary r = run_simulation(s).summary;
        EXPECT_TRUE(std::isfinite(r.e_max_m) && std::isfinite(r.e_rms_m)) << controller;
        EXPECT_LE(r.e_rms_m, r.e_max_m);
        EXPECT_LE(r.contour_err_max_m, r.e_max_m + 1e-12);
        EXPECT_GT(r.path_length_m, 0.5 * r.reference_length_m) << controller;
      }
    }
  }
}

// Issue 25 item 4: a run that would take longer than the machine is sized for is refused
// before its first step: an hour's settling at 1 kHz alone is 3.6e6 steps, the bound 4e5.
TEST(Simulation, MoreStepsThanTheBoundAreRefusedBeforeTheFirst) {
  Scenario s = paper();
  s.control_rate_hz = 1000.0;
  s.sim.settle_s = 3600.0;
  int steps = 0;
  try {
    (void)run_simulation(s, [&](const StepRecord&) { ++steps; });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("the simulation would take ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than the 400000 it is sized for"),
              std::string::npos);
  }
  EXPECT_EQ(steps, 0);
}

}  // namespace
}  // namespace ddmr::sim
