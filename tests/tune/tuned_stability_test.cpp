// The committed tuned coefficients (config/tuned/*.yaml) keep the documented stability bound
// (lib/control/include/ddmr/control/stability_bound.hpp, docs/tuning.md "Stability bounds"),
// and Table II, for contrast, is reported.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/stability_bound.hpp"

namespace ddmr::control {
namespace {

StabilityCheck check_file(const std::string& name) {
  const scenario::Scenario s =
      config::load_scenario(DDMR_SOURCE_DIR "/config/tuned/" + name + ".yaml");
  const StabilityCheck c =
      check_stability(s.controller, s.profile.limits.v_max_m_s, s.realistic.motor_time_constant_s);
  std::printf("%s: smallest delay margin %.1f ms (%s)\n", name.c_str(), c.delay_margin_s * 1e3,
              c.where.c_str());
  return c;
}

TEST(TunedStability, EveryTunedControllerKeepsTheBound) {
  for (const char* name : {"variable_pid", "fixed_pid", "kanayama"}) {
    const StabilityCheck c = check_file(name);
    EXPECT_TRUE(c.known) << name;
    EXPECT_TRUE(c.stable) << name << ": " << c.where;
    EXPECT_GE(c.delay_margin_s, kRequiredDelay_s) << name << ": " << c.where;
  }
}

TEST(TunedStability, TableIIIsUnstableLinearisedOnTheRealMotor) {
  // K_I = 1550 with a 50 ms motor: docs/results.md's 36 mm and saturation, here as a pole in
  // the right half-plane.
  ControllerConfig table_ii;
  table_ii.kind = "variable_pid";
  const StabilityCheck c = check_stability(table_ii, 0.3, 0.05);
  std::printf("Table II: stable %d, smallest delay margin %.1f ms (%s)\n", c.stable,
              c.delay_margin_s * 1e3, c.where.c_str());
  EXPECT_FALSE(c.within_bound());
}

TEST(TunedStability, FeedforwardHasNothingToCheck) {
  ControllerConfig ff;
  ff.kind = "feedforward";
  const StabilityCheck c = check_stability(ff, 0.3, 0.05);
  EXPECT_FALSE(c.known);
  EXPECT_TRUE(c.within_bound());
}

}  // namespace
}  // namespace ddmr::control
