#include "ddmr/control/pid_channel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ddmr::control {
namespace {

TEST(GainSchedule, IsEquation14WithTableII) {
  const GainSchedule table2;  // a1=12 a2=100 b1=1550 b2=0.1 c1=0.3 c2=144
  const PidGains g = table2.at(0.01);
  EXPECT_DOUBLE_EQ(g.kp, 12.0 + 100.0 * 0.01);
  EXPECT_DOUBLE_EQ(g.ki, 1550.0 - 0.1 * 0.01);
  EXPECT_DOUBLE_EQ(g.kd, 0.3 + 144.0 * 0.01);
  EXPECT_EQ(table2.at(20000.0).ki, 0.0);  // floored beyond e = b1 / b2
  const GainSchedule fixed = GainSchedule::fixed({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(fixed.at(5.0).kp, 1.0);
  EXPECT_DOUBLE_EQ(fixed.at(5.0).ki, 2.0);
  EXPECT_DOUBLE_EQ(fixed.at(5.0).kd, 3.0);
}

TEST(PidChannel, IntegratesAConstantError) {
  PidChannel pid;
  double u = 0.0;
  for (int i = 0; i < 100; ++i) {
    u = pid.step(0.5, {0.0, 2.0, 0.0}, 0.01);
  }
  // The integral term after n steps is ki e n dt; the output uses the state before the
  // last increment.
  EXPECT_NEAR(pid.integral_term(), 2.0 * 0.5 * 100 * 0.01, 1e-12);
  EXPECT_NEAR(u, 2.0 * 0.5 * 99 * 0.01, 1e-12);
}

TEST(PidChannel, BumplessStartAndFilteredDerivative) {
  PidChannelLimits limits;
  limits.derivative_filter_tau_s = 0.05;
  PidChannel pid(limits);
  // A large initial error gives no derivative kick.
  EXPECT_DOUBLE_EQ(pid.step(3.0, {0.0, 0.0, 1.0}, 0.001), 0.0);
  // A ramp e = 3 + 2 t: the filtered derivative settles to 2.
  double u = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    u = pid.step(3.0 + 2.0 * i * 0.001, {0.0, 0.0, 1.0}, 0.001);
  }
  EXPECT_NEAR(u, 2.0, 1e-9);
  // First-order response: after one time constant of a fresh ramp, 1 - 1/e of the way.
  PidChannel fresh(limits);
  (void)fresh.step(0.0, {0.0, 0.0, 1.0}, 0.001);
  for (int i = 1; i <= 50; ++i) {
    u = fresh.step(i * 0.001, {0.0, 0.0, 1.0}, 0.001);
  }
  EXPECT_NEAR(u, 1.0 - std::exp(-1.0), 0.01);
}

TEST(PidChannel, SaturatesAndDoesNotWindUp) {
  PidChannelLimits limits;
  limits.output_limit = 1.0;
  limits.anti_windup_time_s = 0.05;
  PidChannel with(limits);
  limits.anti_windup_time_s = 0.0;  // clamp only at the (large) integral limit
  PidChannel without(limits);
  const PidGains g{1.0, 10.0, 0.0};
  for (int i = 0; i < 1000; ++i) {
    EXPECT_LE(std::abs(with.step(1.0, g, 0.01)), 1.0);
    (void)without.step(1.0, g, 0.01);
  }
  EXPECT_TRUE(with.saturated());
  // Back-calculation keeps the integral term near the limit; without it, it runs away.
  EXPECT_LT(with.integral_term(), 1.5);
  EXPECT_GT(without.integral_term(), 50.0);
  // When the error reverses, the anti-windup channel leaves saturation at once.
  EXPECT_LT(with.step(-1.0, g, 0.01), 0.5);
  EXPECT_DOUBLE_EQ(without.step(-1.0, g, 0.01), 1.0);
}

TEST(PidChannel, IntegralClamp) {
  PidChannelLimits limits;
  limits.integral_limit = 0.2;
  PidChannel pid(limits);
  for (int i = 0; i < 1000; ++i) {
    (void)pid.step(1.0, {0.0, 5.0, 0.0}, 0.01);
  }
  EXPECT_DOUBLE_EQ(pid.integral_term(), 0.2);
}

TEST(PidChannel, HoldsOnBadTimestampOrNaN) {
  PidChannel pid;
  const double u = pid.step(1.0, {2.0, 0.0, 0.0}, 0.01);
  EXPECT_DOUBLE_EQ(pid.step(5.0, {2.0, 0.0, 0.0}, 0.0), u);
  EXPECT_DOUBLE_EQ(pid.step(std::numeric_limits<double>::quiet_NaN(), {2.0, 0.0, 0.0}, 0.01), u);
}

}  // namespace
}  // namespace ddmr::control
