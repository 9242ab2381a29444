#include "ddmr/tune/tuner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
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
  const TuningObjective objective(s, nominal_case_set(s, 1), 2);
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
  const TuningObjective objective(s, nominal_case_set(s, 1), 2);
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
  r.e_max_estimate_m = 0.005;             // 1
  r.e_rms_estimate_m = 0.002;             // 1
  r.heading_err_max_estimate_rad = 0.05;  // 1
  r.e_max_m = 1.0;                        // the ground truth's: not costed
  r.heading_err_max_rad = 1.0;
  r.steps = 100;
  r.saturated_steps = 5;            // 20 * 0.05 = 1
  r.command_rate_rms_rad_s2 = 200;  // 1
  EXPECT_NEAR(cost_of(r), 5.0, 1e-12);
  // Off the path at the start: the errors after the correction count, not the offset.
  r.e_max_estimate_settled_m = 0.0025;             // 0.5
  r.heading_err_max_estimate_settled_rad = 0.025;  // 0.5
  EXPECT_NEAR(cost_of(r, true), 4.0, 1e-12);
  r.e_max_estimate_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(cost_of(r), 1e9);
}

TEST(TuningCase, TheRobustSetSpansWhatTheIssueAsksFor) {
  scenario::Scenario base = short_scenario("variable_pid");
  base.tracking.prediction.latency_s = 0.01;
  const std::vector<TuningCase> set = robust_case_set(base, 7);
  ASSERT_EQ(set.size(), 16u);
  double lag_min = 1, lag_max = 0, rate_min = 1e9, rate_max = 0, offset_max = 0, theta_max = 0;
  int latency_min = 9, latency_max = 0;
  double radius_min = 2, radius_max = 0, slip_max = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const TuningCase& c = set[i];
    EXPECT_EQ(c.seed, 7 + i);
    lag_min = std::min(lag_min, c.motor_time_constant_s);
    lag_max = std::max(lag_max, c.motor_time_constant_s);
    latency_min = std::min(latency_min, c.command_latency_steps);
    latency_max = std::max(latency_max, c.command_latency_steps);
    rate_min = std::min(rate_min, c.rate_hz);
    rate_max = std::max(rate_max, c.rate_hz);
    offset_max = std::max(offset_max, std::hypot(c.start_offset.x_m, c.start_offset.y_m));
    theta_max = std::max(theta_max, std::abs(c.start_offset.theta_rad));
    radius_min = std::min({radius_min, c.wheel_radius_scale_left, c.wheel_radius_scale_right});
    radius_max = std::max({radius_max, c.wheel_radius_scale_left, c.wheel_radius_scale_right});
    slip_max = std::max(slip_max, c.slip_std);
  }
  EXPECT_DOUBLE_EQ(lag_min, 0.03);
  EXPECT_DOUBLE_EQ(lag_max, 0.12);
  EXPECT_EQ(latency_min, 0);
  EXPECT_EQ(latency_max, 2);
  EXPECT_DOUBLE_EQ(rate_min, 50.0);
  EXPECT_DOUBLE_EQ(rate_max, 200.0);
  EXPECT_NEAR(offset_max, 0.1, 1e-12);
  EXPECT_NEAR(theta_max, 10.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(radius_min, 0.99);
  EXPECT_DOUBLE_EQ(radius_max, 1.01);
  EXPECT_GT(slip_max, 0.0);

  // The plant's latency changes under a fixed compensation; the rate scales it.
  const TuningCase& late = set[5];
  ASSERT_EQ(late.command_latency_steps, 2);
  const scenario::Scenario a = apply_case(base, late);
  EXPECT_EQ(a.realistic.command_latency_steps, 2);
  EXPECT_DOUBLE_EQ(a.tracking.prediction.latency_s, 0.01);
  const scenario::Scenario b = apply_case(base, set[6]);  // 50 Hz
  ASSERT_DOUBLE_EQ(b.control_rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(b.tracking.prediction.latency_s, 0.02);
  EXPECT_EQ(b.plant, scenario::PlantKind::kRealistic);
}

TEST(TuningObjective, TheRobustCostWeighsTheMeanAndTheWorstQuarter) {
  // Eight cases of one short run: the worst quarter is the two largest costs.
  const scenario::Scenario s = short_scenario("kanayama");
  std::vector<TuningCase> set = nominal_case_set(s, 1);
  set.push_back(robust_case_set(s, 1)[5]);  // latency 2 periods
  set.push_back(robust_case_set(s, 1)[6]);  // 50 Hz
  const TuningObjective mean(s, set, 2, Aggregate::kMean);
  const TuningObjective quarter(s, set, 2, Aggregate::kWorstQuarter);
  const Evaluation m = mean.evaluate(s.controller);
  const Evaluation q = quarter.evaluate(s.controller);
  ASSERT_EQ(m.costs.size(), 8u);
  std::vector<double> c = m.costs;
  std::sort(c.begin(), c.end());
  double sum = 0.0;
  for (double x : c) {
    sum += x;
  }
  EXPECT_NEAR(m.cost, sum / 8.0, 1e-12 * sum);
  EXPECT_NEAR(q.cost, 0.5 * sum / 8.0 + 0.5 * 0.5 * (c[7] + c[6]), 1e-12 * c[7]);
  EXPECT_EQ(q.worst_cost, c[7]);
}

}  // namespace
}  // namespace ddmr::tune
