#include "ddmr/runlog/run_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "ddmr/trajectory/curve_builder.hpp"

namespace ddmr::runlog {
namespace {

std::string printed(long steps, long saturated) {
  RunSummary s;
  s.controller = "variable_pid";
  s.plant = "realistic";
  s.steps = steps;
  s.saturated_steps = saturated;
  std::ostringstream out;
  print_summary(out, s);
  return out.str();
}

// A run whose wheels sat at their limit most of the time says so beside its errors: those
// errors are the limit's, not the controller's.
TEST(PrintSummary, WarnsWhenTheWheelsWereSaturatedInMoreThanATenthOfThePeriods) {
  const std::string text = printed(2851, 2209);
  EXPECT_NE(text.find("(2851 steps, 2209 wheel-saturated)"), std::string::npos);
  EXPECT_NE(text.find("warning               the wheels were at their speed limit in 77 % of the "
                      "periods"),
            std::string::npos)
      << text;
}

TEST(PrintSummary, SaysNothingMoreAtATenthOrLess) {
  EXPECT_EQ(printed(2850, 285).find("warning"), std::string::npos);
  EXPECT_EQ(printed(2850, 0).find("warning"), std::string::npos);
  EXPECT_EQ(printed(0, 0).find("warning"), std::string::npos);
  EXPECT_NE(printed(2850, 286).find("warning"), std::string::npos);
}

// The summary's 3-sigma is of the last step's covariance: semi-axes 3 sqrt(eigenvalue) of the
// position block, the heading's 3 sqrt(var), printed in mm and deg and written in m and rad.
TEST(PrintSummary, TheFinalThreeSigmaIsTheLastStepsCovariance) {
  RunSummary s;
  s.final_position_3sigma_major_m = 0.006;
  s.final_position_3sigma_minor_m = 0.003;
  s.final_heading_3sigma_rad = 0.25;
  std::ostringstream out;
  print_summary(out, s);
  EXPECT_NE(
      out.str().find("final 3-sigma         position 6.000 mm x 3.000 mm, heading 14.3239 deg"),
      std::string::npos)
      << out.str();
  std::ostringstream json;
  write_summary_json(json, s);
  EXPECT_NE(json.str().find("\"final_position_3sigma_major_m\": 0.006"), std::string::npos)
      << json.str();
  EXPECT_NE(json.str().find("\"final_heading_3sigma_rad\": 0.25,"), std::string::npos);
}

TEST(RunMetrics, TheFinalThreeSigmaIsOfTheLastStep) {
  const trajectory::NurbsCurve curve =
      trajectory::curve_from_control_points({{0, 0}, {0.5, 0}, {1, 0}}, 2);
  RunMetrics m(curve, 1.0, 1.0, false);
  StepRecord first{};
  first.estimate_covariance = {1.0, 0.0, 1.0, 0.0, 0.0, 1.0};
  m.add(first, false);
  StepRecord last{};
  last.t_s = 0.01;
  last.estimate_covariance = {4e-6, 0.0, 1e-6, 0.0, 0.0, 1e-4};
  m.add(last, false);
  const RunSummary s = m.summary();
  EXPECT_NEAR(s.final_position_3sigma_major_m, 6e-3, 1e-12);
  EXPECT_NEAR(s.final_position_3sigma_minor_m, 3e-3, 1e-12);
  EXPECT_NEAR(s.final_heading_3sigma_rad, 0.03, 1e-12);
}

}  // namespace
}  // namespace ddmr::runlog
