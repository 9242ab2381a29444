#include "ddmr/tune/tuner.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "ddmr/config/scenario_loader.hpp"

namespace ddmr::tune {
namespace {

scenario::Scenario short_scenario(const std::string& controller) {
  scenario::Scenario s = config::load_scenario(DDMR_SOURCE_DIR "/tests/data/short-run.yaml");
  s.plant = scenario::PlantKind::kRealistic;
  s.control_rate_hz = 100.0;
  s.controller.kind = controller;
  return s;
}

// A small budget on a short trajectory: the tuned cost must beat Table II's.
TEST(Tuner, SmallBudgetBeatsTheStartingCoefficients) {
  const scenario::Scenario s = short_scenario("variable_pid");
  const ParameterSpace space("variable_pid", s.controller);
  EXPECT_EQ(space.size(), 18u);
  const TuningObjective objective(s, perturbation_set(1), 2);
  TuneOptions o;
  o.budget = 60;
  o.starts = 1;
  int calls = 0;
  const TuneResult r = tune(space, objective, o, [&](int, double, double) { ++calls; });
  EXPECT_EQ(calls, 60);
  EXPECT_LT(r.best_cost, r.start_cost);
  EXPECT_DOUBLE_EQ(r.start_values[0], 12.0);    // x.a1 of Table II
  EXPECT_DOUBLE_EQ(r.start_values[2], 1550.0);  // x.b1
  // The tuned config really is better when simulated again.
  EXPECT_NEAR(objective.evaluate(r.best).cost, r.best_cost, 1e-12);
}

TEST(Tuner, IsDeterministicForASeed) {
  const scenario::Scenario s = short_scenario("kanayama");
  const ParameterSpace space("kanayama", s.controller);
  const TuningObjective objective(s, perturbation_set(1), 2);
  TuneOptions o;
  o.budget = 25;
  const TuneResult a = tune(space, objective, o);
  const TuneResult b = tune(space, objective, o);
  EXPECT_EQ(a.best_cost, b.best_cost);
  EXPECT_EQ(a.best_values, b.best_values);
}

TEST(Tuner, FeedforwardHasNothingToTune) {
  EXPECT_THROW(ParameterSpace("feedforward", {}), std::invalid_argument);
}

TEST(TuningObjective, CostAddsTheNormalisedTerms) {
  runlog::RunSummary r;
  r.e_max_m = 0.005;             // 1
  r.e_rms_m = 0.002;             // 1
  r.heading_err_max_rad = 0.05;  // 1
  r.steps = 100;
  r.saturated_steps = 50;           // 2 * 0.5 = 1
  r.command_rate_rms_rad_s2 = 200;  // 1
  EXPECT_NEAR(cost_of(r), 5.0, 1e-12);
  r.e_max_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cost_of(r), 1e9);
}

}  // namespace
}  // namespace ddmr::tune
