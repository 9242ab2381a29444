#include "ddmr/control/variable_pid_controller.hpp"

#include <gtest/gtest.h>

namespace ddmr::control {
namespace {

ControllerInput input(kinematics::Pose2 desired, kinematics::Pose2 actual) {
  ControllerInput in;
  in.desired = desired;
  in.desired_twist = {0.3, 0.1};
  in.estimate = actual;
  in.dt_s = 0.001;
  return in;
}

TEST(VariablePid, ZeroErrorGivesTheFeedforward) {
  VariablePidController c({});
  const ControllerOutput out = c.step(input({1, 2, 0.5}, {1, 2, 0.5}));
  EXPECT_DOUBLE_EQ(out.command.v_m_s, 0.3);
  EXPECT_DOUBLE_EQ(out.command.omega_rad_s, 0.1);
  EXPECT_DOUBLE_EQ(out.gains.kp, 12.0);
}

TEST(VariablePid, FirstStepIsProportionalWithScheduledGain) {
  // Robot 1 cm behind the reference along its heading: e_xr = 0.01, e = 0.01.
  VariablePidController c({});
  const ControllerOutput out = c.step(input({0.01, 0, 0}, {0, 0, 0}));
  const double kp = 12.0 + 100.0 * 0.01;
  EXPECT_DOUBLE_EQ(out.gains.kp, kp);
  EXPECT_NEAR(out.command.v_m_s, 0.3 + kp * 0.01, 1e-12);  // stable: speed up to catch up
  EXPECT_DOUBLE_EQ(out.command.omega_rad_s, 0.1);
}

TEST(VariablePid, LateralErrorTurnsTowardsTheReference) {
  VariablePidController c({});
  const ControllerOutput left = c.step(input({0, 0.01, 0}, {0, 0, 0}));
  EXPECT_GT(left.command.omega_rad_s, 0.1);
}

TEST(VariablePid, PaperLiteralSignFlipsTheCorrection) {
  VariablePidConfig cfg;
  cfg.sign = SignConvention::kPaperLiteral;
  VariablePidController c(cfg);
  const ControllerOutput out = c.step(input({0.01, 0, 0}, {0, 0, 0}));
  EXPECT_NEAR(out.command.v_m_s, 0.3 - 13.0 * 0.01, 1e-12);  // slows down: the error grows
}

}  // namespace
}  // namespace ddmr::control
