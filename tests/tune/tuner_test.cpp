#include "ddmr/tune/tuner.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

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

// The search space comes from the controllers' descriptors; its order and bounds are those
// config/tuned/*.yaml and docs/tuning.md were found with.
TEST(ParameterSpace, OrderAndBoundsOfEachController) {
  const ParameterSpace v("variable_pid", {});
  ASSERT_EQ(v.size(), 18u);
  const char* coefficients[] = {"a1", "a2", "b1", "b2", "c1", "c2"};
  const double lower[] = {0.01, 1e-3, 1e-3, 1e-4, 1e-4, 1e-3};
  const double upper[] = {200.0, 1e4, 5000.0, 1e4, 50.0, 1e3};
  std::size_t i = 0;
  for (const std::string channel : {"x", "y", "theta"}) {
    for (std::size_t k = 0; k < 6; ++k, ++i) {
      EXPECT_EQ(v.parameters()[i].name, channel + "." + coefficients[k]);
      EXPECT_EQ(v.parameters()[i].lower, lower[k]);
      EXPECT_EQ(v.parameters()[i].upper, upper[k]);
    }
  }
  EXPECT_EQ(v.parameters()[17].start, 144.0);  // theta.c2 of Table II

  const ParameterSpace f("fixed_pid", {});
  ASSERT_EQ(f.size(), 9u);
  EXPECT_EQ(f.parameters()[0].name, "x.kp");
  EXPECT_EQ(f.parameters()[4].name, "y.ki");
  EXPECT_EQ(f.parameters()[8].name, "theta.kd");
  EXPECT_EQ(f.parameters()[4].upper, 5000.0);
  EXPECT_EQ(f.parameters()[8].lower, 1e-4);

  const ParameterSpace k("kanayama", {});
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k.parameters()[0].name, "kx_1_s");
  EXPECT_EQ(k.parameters()[1].name, "ky_1_m2");
  EXPECT_EQ(k.parameters()[2].name, "ktheta_1_m");
  EXPECT_EQ(k.parameters()[1].upper, 1e4);
  EXPECT_EQ(k.parameters()[2].upper, 500.0);

  // apply() sets the controller's own keys and keeps the rest of the config.
  control::ControllerConfig start;
  start.choose("sign", "paper_literal");
  const control::ControllerConfig c = k.apply(std::vector<double>{0.0, 1.0, 2.0});
  EXPECT_EQ(c.kind, "kanayama");
  EXPECT_DOUBLE_EQ(c.value("kanayama.ky_1_m2"), 10.0);
  EXPECT_EQ(ParameterSpace("variable_pid", start).apply(v.start_point()).choice("sign"),
            "paper_literal");
}

TEST(Tuner, FeedforwardHasNothingToTune) {
  EXPECT_THROW(ParameterSpace("feedforward", {}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace("lqr", {}), std::invalid_argument);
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
