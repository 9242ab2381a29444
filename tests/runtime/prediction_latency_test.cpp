// The predictor's latency against the measured one: auto takes it after the settle time,
// a fixed one more than a period off is warned about once.

#include "ddmr/runtime/prediction_latency.hpp"

#include <gtest/gtest.h>

namespace ddmr::runtime {
namespace {

TEST(PredictionLatency, AutoTakesTheMeasuredLatencyOnceSettledAndFollowsItByHalfAPeriod) {
  PredictionLatency p({true, 0.01, 0.01});
  EXPECT_DOUBLE_EQ(p.used_s(), 0.01);        // the guess: one period
  EXPECT_EQ(p.update(1.9, 0.032, 500), "");  // before the settle time
  EXPECT_EQ(p.update(2.5, 0.032, 49), "");   // too few commands
  EXPECT_DOUBLE_EQ(p.used_s(), 0.01);
  const std::string taken = p.update(2.5, 0.032, 50);
  EXPECT_NE(taken.find("auto: the prediction takes the measured command latency, 32.0 ms"),
            std::string::npos)
      << taken;
  EXPECT_DOUBLE_EQ(p.used_s(), 0.032);
  EXPECT_EQ(p.update(3.0, 0.0365, 80), "");  // 4.5 ms: within half a period
  EXPECT_DOUBLE_EQ(p.used_s(), 0.032);
  EXPECT_NE(p.update(3.5, 0.0375, 90), "");  // 5.5 ms: taken again
  EXPECT_DOUBLE_EQ(p.used_s(), 0.0375);
  EXPECT_NE(p.update(4.0, 0.9, 90), "");  // the predictor's bound
  EXPECT_DOUBLE_EQ(p.used_s(), 0.5);
  EXPECT_FALSE(p.mismatch_warned());
}

TEST(PredictionLatency, AFixedLatencyMoreThanAPeriodOffIsOneWarningNamingTheRightPeriods) {
  PredictionLatency p({false, 0.01, 0.01});
  EXPECT_EQ(p.update(3.0, 0.0195, 100), "");        // 0.95 periods off
  const std::string w = p.update(3.5, 0.032, 120);  // 2.2 periods off
  EXPECT_NE(w.find("warning: controller.prediction.latency_s (0.01 s) is not the measured "
                   "command latency (32.0 ms, median of 120 commands, 10 ms a period): the "
                   "prediction is -2.2 periods off; give "
                   "controller.prediction.latency_periods: 3 or latency_s: auto"),
            std::string::npos)
      << w;
  EXPECT_TRUE(p.mismatch_warned());
  EXPECT_EQ(p.update(4.0, 0.05, 200), "");  // once
  EXPECT_DOUBLE_EQ(p.used_s(), 0.01);       // a fixed latency stays
  PredictionLatency far({false, 0.01, 0.01});
  EXPECT_NE(far.update(3.0, 0.2, 100).find("give latency_s: auto"), std::string::npos);
}

TEST(PredictionLatency, WithThePredictionOffNothingIsCompared) {
  PredictionLatency p({false, 0.0, 0.01, false});
  EXPECT_EQ(p.update(3.0, 0.05, 100), "");
  EXPECT_DOUBLE_EQ(p.measured_s(), 0.05);  // still measured, for the summary
  EXPECT_EQ(p.samples(), 100u);
}

}  // namespace
}  // namespace ddmr::runtime
