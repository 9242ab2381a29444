#include "ddmr/loop/state_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ddmr::loop {
namespace {

constexpr kinematics::DiffDriveGeometry kGeometry{0.05, 0.3};  // r, 2l

TEST(StatePredictor, WithoutLatencyThePoseIsTheMeasuredOne) {
  StatePredictor p(kGeometry, {0.0, 0.05});
  p.record(0.0, {5.0, 5.0});
  const kinematics::Pose2 pose{1.0, 2.0, 0.5};
  const kinematics::Pose2 out = p.predict(0.01, pose, {5.0, 5.0});
  EXPECT_EQ(out.x_m, 1.0);
  EXPECT_EQ(out.y_m, 2.0);
  EXPECT_EQ(out.theta_rad, 0.5);
}

TEST(StatePredictor, AnIdealMotorDrivesTheCommandInFlightForTheLatency) {
  // tau = 0: the wheels are at the command at once. Latency 30 ms, one command in flight
  // (sent 10 ms ago): the robot drives r w L straight ahead along its heading.
  StatePredictor p(kGeometry, {0.03, 0.0});
  p.record(0.99, {4.0, 4.0});
  const double heading = 0.7;
  const kinematics::Pose2 out = p.predict(1.0, {0.0, 0.0, heading}, {4.0, 4.0});
  const double distance = 0.05 * 4.0 * 0.03;
  EXPECT_NEAR(out.x_m, distance * std::cos(heading), 1e-12);
  EXPECT_NEAR(out.y_m, distance * std::sin(heading), 1e-12);
  EXPECT_NEAR(out.theta_rad, heading, 1e-12);
}

TEST(StatePredictor, CommandsTakeOverInTheOrderTheyWereSentOneLatencyLater) {
  // Latency 2 periods of 10 ms, tau = 0: over [t, t+10 ms) the command sent at t-20 ms acts,
  // over [t+10, t+20 ms) the one sent at t-10 ms. Distance r (u1 + u2) dt.
  StatePredictor p(kGeometry, {0.02, 0.0});
  p.record(0.97, {100.0, 100.0});  // already replaced before t: must not count
  p.record(0.98, {2.0, 2.0});
  p.record(0.99, {6.0, 6.0});
  const kinematics::Pose2 out = p.predict(1.0, {0.0, 0.0, 0.0}, {2.0, 2.0});
  EXPECT_NEAR(out.x_m, 0.05 * (2.0 + 6.0) * 0.01, 1e-12);
  EXPECT_NEAR(out.y_m, 0.0, 1e-12);
}

TEST(StatePredictor, TheMotorLagFollowsTheFirstOrderClosedForm) {
  // Both wheels from w0 towards u with time constant tau over the latency L:
  // distance = r (u L + (w0 - u) tau (1 - exp(-L / tau))).
  const double tau = 0.05;
  const double latency = 0.04;
  StatePredictor p(kGeometry, {latency, tau});
  for (int k = 0; k < 10; ++k) {
    p.record(0.9 + 0.01 * k, {8.0, 8.0});
  }
  const double w0 = 2.0;
  const double u = 8.0;
  const kinematics::Pose2 out = p.predict(1.0, {0.0, 0.0, 0.0}, {w0, w0});
  const double expected = 0.05 * (u * latency + (w0 - u) * tau * (1.0 - std::exp(-latency / tau)));
  // The substep takes the mean of each substep's end speeds (trapezoid): second order.
  EXPECT_NEAR(out.x_m, expected, 1e-6 * expected);
}

TEST(StatePredictor, ATurnInPlaceTurnsByTheClosedFormAngle) {
  // Wheels -w, +w: omega = r (2 w) / (2 l) = r w / l, for the latency.
  StatePredictor p(kGeometry, {0.05, 0.0});
  p.record(0.99, {-3.0, 3.0});
  const kinematics::Pose2 out = p.predict(1.0, {0.5, -0.5, 0.0}, {-3.0, 3.0});
  EXPECT_NEAR(out.theta_rad, 0.05 * 3.0 / 0.15 * 0.05, 1e-12);
  EXPECT_NEAR(out.x_m, 0.5, 1e-12);
  EXPECT_NEAR(out.y_m, -0.5, 1e-12);
}

TEST(StatePredictor, AfterResetTheWheelsKeepTheirMeasuredSpeedUntilACommandActs) {
  // Nothing recorded since reset: the measured speed is the best guess of what drives them.
  StatePredictor p(kGeometry, {0.02, 0.0});
  p.record(0.5, {9.0, 9.0});
  p.reset();
  const kinematics::Pose2 out = p.predict(1.0, {0.0, 0.0, 0.0}, {1.0, 1.0});
  EXPECT_NEAR(out.x_m, 0.05 * 1.0 * 0.02, 1e-12);
}

TEST(StatePredictor, AHistoryLongerThanItKeepsTakesTheOldestKept) {
  // More commands than kHistory, latency longer than the kept history: the overwritten ones
  // are taken as the oldest kept (not as the measured speed).
  const double dt = 0.001;
  const std::size_t n = StatePredictor::kHistory + 10;
  StatePredictor p(kGeometry, {0.2, 0.0});
  for (std::size_t k = 0; k < n; ++k) {
    p.record(1.0 - dt * static_cast<double>(n - k), {4.0, 4.0});
  }
  const kinematics::Pose2 out = p.predict(1.0, {0.0, 0.0, 0.0}, {0.0, 0.0});
  EXPECT_NEAR(out.x_m, 0.05 * 4.0 * 0.2, 1e-9);
}

}  // namespace
}  // namespace ddmr::loop
