#include "ddmr/control/stability_margin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ddmr::control {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(StabilityMargin, AnIntegratorLoopTakesAQuarterTurnOfDelay) {
  // L = k / s: crossover at k, phase margin pi/2, delay margin pi / (2 k).
  const LoopMargins m = longitudinal_margins({8.0, 0.0, 0.0}, {0.0, 0.0});
  ASSERT_TRUE(m.stable_without_delay);
  EXPECT_NEAR(m.crossover_rad_s, 8.0, 1e-9);
  EXPECT_NEAR(m.phase_margin_rad, kPi / 2, 1e-9);
  EXPECT_NEAR(m.delay_margin_s, kPi / 16.0, 1e-9);
}

TEST(StabilityMargin, TheMotorLagTakesItsPhaseAtCrossover) {
  // L = k / (s (tau s + 1)): |L| = 1 at w sqrt(1 + tau^2 w^2) = k; PM = pi/2 - atan(tau w).
  const double k = 10.0;
  const double tau = 0.05;
  const LoopMargins m = longitudinal_margins({k, 0.0, 0.0}, {tau, 0.0});
  const double w = std::sqrt((-1.0 + std::sqrt(1.0 + 4.0 * tau * tau * k * k)) / (2 * tau * tau));
  ASSERT_TRUE(m.stable_without_delay);
  EXPECT_NEAR(m.crossover_rad_s, w, 1e-9 * w);
  EXPECT_NEAR(m.phase_margin_rad, kPi / 2 - std::atan(tau * w), 1e-9);
  EXPECT_NEAR(m.delay_margin_s, (kPi / 2 - std::atan(tau * w)) / w, 1e-9);
}

TEST(StabilityMargin, TheLateralLoopIsStableExactlyWhereRouthHurwitzSaysSo) {
  // PI on both lateral channels, no lag: s^3 + kt s^2 + (it + v ky) s + v iy = 0 is stable
  // iff all coefficients are positive and kt (it + v ky) > v iy.
  const double v = 0.3;
  const double kt = 4.0;
  const double it = 2.0;
  const double ky = 10.0;
  const double boundary = kt * (it + v * ky) / v;  // iy at the boundary: 66.67
  EXPECT_TRUE(lateral_margins({ky, 0.95 * boundary, 0.0}, {kt, it, 0.0}, v, {0.0, 0.0})
                  .stable_without_delay);
  EXPECT_FALSE(lateral_margins({ky, 1.05 * boundary, 0.0}, {kt, it, 0.0}, v, {0.0, 0.0})
                   .stable_without_delay);
  // P only: s^2 + kt s + v ky, stable for any positive gains; negative ky is not.
  EXPECT_TRUE(lateral_margins({ky, 0.0, 0.0}, {kt, 0.0, 0.0}, v, {0.0, 0.0}).stable_without_delay);
  EXPECT_FALSE(
      lateral_margins({-ky, 0.0, 0.0}, {kt, 0.0, 0.0}, v, {0.0, 0.0}).stable_without_delay);
}

TEST(StabilityMargin, AnUnstableLoopHasNoDelayMargin) {
  const LoopMargins m = longitudinal_margins({-1.0, 0.0, 0.0}, {0.05, 0.01});
  EXPECT_FALSE(m.stable_without_delay);
  EXPECT_EQ(m.delay_margin_s, 0.0);
}

}  // namespace
}  // namespace ddmr::control
