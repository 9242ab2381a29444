#include "ddmr/runlog/run_metrics.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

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

}  // namespace
}  // namespace ddmr::runlog
