#include "ddmr/calibration/procedure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ddmr::calibration {
namespace {

/// The segment's speed integrated with the midpoint rule (the trapezoid is piecewise linear,
/// so this converges to the exact area as the step shrinks).
double integral(const Segment& s, int steps = 200000) {
  const double h = s.duration_s / steps;
  double sum = 0.0;
  for (int i = 0; i < steps; ++i) {
    sum += s.speed_at((i + 0.5) * h) * h;
  }
  return sum;
}

TEST(Procedure, StopsBetweenLegsThatUndoEachOther) {
  ProcedureConfig c;
  c.repeats = 2;
  const std::vector<Segment> plan = make_plan(c);
  // A stop first, then per repeat four legs each followed by a stop.
  ASSERT_EQ(plan.size(), 1u + 2u * 8u);
  using K = Segment::Kind;
  const K expected[] = {K::kRest, K::kStraight, K::kRest, K::kStraight, K::kRest,
                        K::kSpin, K::kRest,     K::kSpin, K::kRest};
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(plan[i].kind, expected[i]) << i;
    EXPECT_EQ(plan[i + 8].kind, expected[i]) << i + 8;
  }
  EXPECT_EQ(plan[1].sign, 1.0);
  EXPECT_EQ(plan[3].sign, -1.0);
  EXPECT_EQ(plan[5].sign, 1.0);
  EXPECT_EQ(plan[7].sign, -1.0);
  for (std::size_t i = 1; i < plan.size(); ++i) {
    EXPECT_DOUBLE_EQ(plan[i].start_s, plan[i - 1].start_s + plan[i - 1].duration_s);
  }
}

TEST(Procedure, TrapezoidCoversTheAmountInItsClosedFormTime) {
  ProcedureConfig c;  // 2 m at 0.2 m/s, 0.25 m/s^2; 2 turns at 1.5 rad/s, 2 rad/s^2
  const std::vector<Segment> plan = make_plan(c);
  const Segment& straight = plan[1];
  // T = D / v + v / a = 2 / 0.2 + 0.2 / 0.25 = 10.8 s.
  EXPECT_NEAR(straight.duration_s, 10.8, 1e-12);
  EXPECT_NEAR(integral(straight), 2.0, 1e-6);
  EXPECT_DOUBLE_EQ(straight.speed_at(5.0), 0.2);
  EXPECT_DOUBLE_EQ(straight.speed_at(0.4), 0.25 * 0.4);
  EXPECT_EQ(straight.speed_at(-0.1), 0.0);
  EXPECT_EQ(straight.speed_at(10.9), 0.0);
  const Segment& back = plan[3];
  EXPECT_NEAR(integral(back), -2.0, 1e-6);
  const Segment& spin = plan[5];
  EXPECT_NEAR(spin.duration_s, 4.0 * std::numbers::pi / 1.5 + 1.5 / 2.0, 1e-12);
  EXPECT_NEAR(integral(spin), 4.0 * std::numbers::pi, 1e-5);
  EXPECT_EQ(plan[0].speed_at(1.0), 0.0);  // a stop
  // 3 s stops: 9 of them; 4 straights, 4 spins.
  EXPECT_NEAR(plan_duration_s(plan), 9 * 3.0 + 4 * 10.8 + 4 * spin.duration_s, 1e-9);
}

TEST(Procedure, ShortLegIsATriangle) {
  ProcedureConfig c;
  c.straight_m = 0.1;  // below v^2 / a = 0.16 m: the peak is sqrt(a D) = 0.158 m/s
  const std::vector<Segment> plan = make_plan(c);
  const Segment& s = plan[1];
  EXPECT_NEAR(s.peak, std::sqrt(0.25 * 0.1), 1e-15);
  EXPECT_NEAR(s.duration_s, 2.0 * std::sqrt(0.1 / 0.25), 1e-12);
  EXPECT_NEAR(integral(s), 0.1, 1e-7);
}

TEST(Procedure, BadSettingsAreRefused) {
  ProcedureConfig c;
  c.straight_m = 0.0;
  EXPECT_THROW((void)make_plan(c), std::invalid_argument);
  c = {};
  c.repeats = 0;
  EXPECT_THROW((void)make_plan(c), std::invalid_argument);
  c = {};
  c.settle_s = 2.0;  // more than half of the 3 s stop: no second half to record
  EXPECT_THROW((void)make_plan(c), std::invalid_argument);
  c = {};
  c.spin_rate_rad_s = std::nan("");
  EXPECT_THROW((void)make_plan(c), std::invalid_argument);
}

}  // namespace
}  // namespace ddmr::calibration
