#include "ddmr/runtime/control_cycle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "ddmr/control/kanayama_controller.hpp"
#include "ddmr/trajectory/curve_builder.hpp"
#include "ddmr/trajectory/paper_profile.hpp"

namespace ddmr::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A straight 1 m path at 0.2 m/s: 5 s.
struct Fixture {
  trajectory::ReferenceTable reference = trajectory::make_paper_profile(
      trajectory::curve_from_control_points({{0, 0}, {0.5, 0}, {1, 0}}, 2), 0.2, 0.001);
  control::KanayamaController controller{{}};
  estimation::OdometryEstimator estimator;
  loop::TrackingStep tracking{reference, controller, estimator, {{0.0475, 0.3}, 10.0, {}}};
  rt::SpscQueue<SensorSample> sensors{16};
  rt::SpscQueue<hal::WheelCommand> commands{16};
  rt::SpscQueue<StateSample> telemetry{16};
  ControlCycle cycle;
  std::int64_t t0 = 1'000 * kMs;

  explicit Fixture(ControlCycleConfig cc = {}, estimation::EstimatorConfig ec = {-1.0})
      : estimator({{0.0475, 0.3}, 10.0, 40.0, 28000.0}, ec),
        cycle(tracking, sensors, commands, telemetry, cc) {}

  bool at(std::uint64_t k, std::int64_t ms) {
    return cycle({k, t0 + ms * kMs, t0 + ms * kMs, 10 * kMs});
  }
  void frame(std::int64_t received_ms, std::uint64_t mcu_us = 0) {
    SensorSample s;
    s.frame.host_receive_ns = t0 + received_ms * kMs;
    s.frame.board_sample_host_ns = s.frame.host_receive_ns;
    s.frame.mcu_time_us = mcu_us;
    (void)sensors.try_push(s);
  }
  /// A frame received at `received_ms` that the board sampled at `sampled_ms`.
  void frame_sampled(std::int64_t received_ms, std::int64_t sampled_ms) {
    SensorSample s;
    s.frame.host_receive_ns = t0 + received_ms * kMs;
    s.frame.board_sample_host_ns = t0 + sampled_ms * kMs;
    (void)sensors.try_push(s);
  }
  hal::WheelCommand last_command() {
    hal::WheelCommand c{};
    commands.pop_latest(c);
    return c;
  }
};

TEST(ControlCycle, WaitsForTheFirstFrameThenTracks) {
  Fixture f;
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_EQ(f.cycle.state(), RunState::kWaitingForSensor);
  EXPECT_EQ(f.commands.size_approx(), 0u);  // nothing is commanded before a frame
  f.frame(5);
  EXPECT_TRUE(f.at(1, 10));
  EXPECT_EQ(f.cycle.state(), RunState::kTracking);
  const hal::WheelCommand c = f.last_command();
  EXPECT_NEAR(c.left_rad_s, 0.2 / 0.0475, 1e-9);  // feed-forward at the start: v_d / r
  EXPECT_EQ(c.sequence, 1u);
  EXPECT_EQ(c.sensor_receive_ns, f.t0 + 5 * kMs);  // computed from the frame received at 5 ms
  // Valid until its report is run.link_degraded_s (50 ms) old: the link writes zero after.
  EXPECT_EQ(c.valid_until_ns, f.t0 + 55 * kMs);
  StateSample s;
  ASSERT_TRUE(f.telemetry.try_pop(s));
  EXPECT_EQ(s.link, hal::LinkHealth::kOk);
}

// The age of a report when a cycle takes it: the cycle's wake-up minus the host time the board
// sampled it, once per fresh frame (a period without one records nothing).
TEST(ControlCycle, RecordsTheAgeOfEachFreshFrameAtTheCycleThatTakesIt) {
  rt::LatencyHistogram age(100'000);
  ControlCycleConfig cc;
  cc.frame_age = &age;
  Fixture f(cc);
  f.frame(4);  // received at 4 ms, taken at 10 ms: 6 ms old
  EXPECT_TRUE(f.at(0, 10));
  EXPECT_TRUE(f.at(1, 20));  // no new frame
  f.frame(29);               // 1 ms old at 30 ms
  EXPECT_TRUE(f.at(2, 30));
  EXPECT_EQ(age.count(), 2u);
  EXPECT_EQ(age.max_ns(), 6 * kMs);
  EXPECT_EQ(age.min_ns(), 1 * kMs);
  f.frame_sampled(39, 32);  // received 1 ms before, sampled 8 ms before the cycle
  EXPECT_TRUE(f.at(3, 40));
  EXPECT_EQ(age.max_ns(), 8 * kMs);
}

TEST(ControlCycle, TheGroundTruthBesideAFrameReachesTheLogOnlyAndOnlyForThatFrame) {
  Fixture f;
  SensorSample in;
  in.frame.sequence = 4;
  in.frame.host_receive_ns = f.t0;
  in.frame.board_sample_host_ns = in.frame.host_receive_ns;
  in.truth.valid = true;
  in.truth.sequence = 4;
  in.truth.pose = {0.02, -0.01, 0.05};
  in.truth.wheels = {1.0, 2.0};
  ASSERT_TRUE(f.sensors.try_push(in));
  EXPECT_TRUE(f.at(0, 0));
  const hal::WheelCommand with_truth = f.last_command();
  StateSample s;
  ASSERT_TRUE(f.telemetry.pop_latest(s));
  EXPECT_TRUE(s.has_truth);
  EXPECT_EQ(s.record.truth.x_m, 0.02);
  EXPECT_EQ(s.record.truth.y_m, -0.01);
  EXPECT_EQ(s.record.wheel_measured.left_rad_s, 1.0);
  // The controller steered from the frame, not from the truth: the same command without it.
  Fixture g;
  in.truth = {};
  ASSERT_TRUE(g.sensors.try_push(in));
  EXPECT_TRUE(g.at(0, 0));
  const hal::WheelCommand without = g.last_command();
  EXPECT_EQ(with_truth.left_rad_s, without.left_rad_s);
  EXPECT_EQ(with_truth.right_rad_s, without.right_rad_s);
  ASSERT_TRUE(g.telemetry.pop_latest(s));
  EXPECT_FALSE(s.has_truth);
  EXPECT_EQ(s.record.truth.x_m, s.record.estimate.x_m);  // the log falls back to the estimate
  // A truth of another frame is not this frame's.
  Fixture h;
  in.truth.valid = true;
  in.truth.sequence = 3;
  ASSERT_TRUE(h.sensors.try_push(in));
  EXPECT_TRUE(h.at(0, 0));
  ASSERT_TRUE(h.telemetry.pop_latest(s));
  EXPECT_FALSE(s.has_truth);
}

TEST(ControlCycle, NoFirstFrameIsAFault) {
  ControlCycleConfig cc;
  cc.start_timeout_ns = 100 * kMs;
  Fixture f(cc);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_TRUE(f.at(1, 50));
  EXPECT_FALSE(f.at(2, 110));
  EXPECT_EQ(f.cycle.state(), RunState::kFault);
  EXPECT_EQ(f.cycle.fault(), Fault::kNoSensor);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
}

TEST(ControlCycle, LostLinkCommandsZeroHoldsAndResumesKeepingTheMotionMadeMeanwhile) {
  Fixture f;  // lost after 250 ms
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_TRUE(f.at(1, 40));
  EXPECT_NE(f.last_command().left_rad_s, 0.0);
  StateSample s;
  f.telemetry.pop_latest(s);
  EXPECT_EQ(s.link, hal::LinkHealth::kOk);
  const double t_before = f.cycle.trajectory_time_s();
  EXPECT_TRUE(f.at(2, 260));  // lost: hold
  EXPECT_EQ(f.cycle.state(), RunState::kHolding);
  EXPECT_EQ(f.cycle.fault(), Fault::kLinkLost);
  EXPECT_EQ(f.cycle.link_faults(), 1u);
  hal::WheelCommand c = f.last_command();
  EXPECT_EQ(c.left_rad_s, 0.0);
  EXPECT_EQ(c.right_rad_s, 0.0);
  EXPECT_EQ(c.sensor_receive_ns, 0);  // the hold's zero answers no report
  EXPECT_EQ(c.valid_until_ns, 0);
  EXPECT_TRUE(f.at(3, 1000));  // still nothing: still zero
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  // The board lived on (same odometry epoch) and the robot rolled 0.1 m straight ahead
  // while no report came: 0.1 m / (2 pi 0.0475 m) x 28 000 counts = 9 382 counts.
  hal::SensorFrame back;
  back.host_receive_ns = f.t0 + 1005 * kMs;
  back.board_sample_host_ns = back.host_receive_ns;
  back.mcu_time_us = 1'005'000;
  back.left_counts = back.right_counts = 9382;
  ASSERT_TRUE(f.sensors.try_push({back, {}}));
  EXPECT_TRUE(f.at(4, 1010));
  EXPECT_EQ(f.cycle.state(), RunState::kTracking);
  // The reference clock paused: it ran at most the loss threshold past the last frame.
  EXPECT_LT(f.cycle.trajectory_time_s() - t_before, 0.25);
  f.telemetry.pop_latest(s);
  // The motion is in the estimate (plus 5 ms of extrapolation at ~0.1 m/s: 0.5 mm).
  EXPECT_NEAR(s.record.estimate.x_m, 0.1005, 2e-4);
  EXPECT_NE(f.last_command().left_rad_s, 0.0);
}

TEST(ControlCycle, ABreakInTheBoardsCountsIsAFaultNeverARecovery) {
  Fixture f;
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_TRUE(f.at(1, 300));  // lost
  EXPECT_EQ(f.cycle.state(), RunState::kHolding);
  hal::SensorFrame back;  // the board lost power: a new odometry epoch
  back.host_receive_ns = f.t0 + 1005 * kMs;
  back.board_sample_host_ns = back.host_receive_ns;
  back.odometry_epoch = 1;
  ASSERT_TRUE(f.sensors.try_push({back, {}}));
  EXPECT_FALSE(f.at(2, 1010));
  EXPECT_EQ(f.cycle.state(), RunState::kFault);
  EXPECT_EQ(f.cycle.fault(), Fault::kEstimateLost);
  EXPECT_GE(f.cycle.estimate_lost_at_s(), 0.0);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
}

// estimator.rest_s: the wheels held at zero for the rest, the reference starting after it.
TEST(ControlCycle, RestsBeforeTheMotion) {
  ControlCycleConfig cc;
  cc.rest_ns = 100 * kMs;
  Fixture f(cc);
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_EQ(f.cycle.state(), RunState::kTracking);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  f.frame(50);
  EXPECT_TRUE(f.at(5, 50));
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  f.frame(100);
  EXPECT_TRUE(f.at(10, 100));
  EXPECT_NEAR(f.last_command().left_rad_s, 0.2 / 0.0475, 1e-9);  // the start's feed-forward
}

// The filter's estimate health lost (here a wheel spinning in the air: its encoder counts, the
// gyro sees no turn, for longer than estimator.health.lost_after_s): the run stops with
// Fault::kEstimateLost and a zero command, and the last sample says why.
TEST(ControlCycle, AFilterWhoseEstimateIsLostStopsTheRun) {
  estimation::EstimatorConfig ec;
  ec.kind = estimation::EstimatorConfig::Kind::kFilter;
  Fixture f({}, ec);
  bool running = true;
  std::int64_t ms = 0;
  for (std::uint64_t k = 0; running && k < 500; ++k, ms += 10) {
    SensorSample s;
    s.frame.host_receive_ns = f.t0 + ms * kMs;
    s.frame.board_sample_host_ns = s.frame.host_receive_ns;
    s.frame.mcu_time_us = static_cast<std::uint64_t>(ms) * 1000;
    s.frame.left_counts = 200 * static_cast<std::int64_t>(k);  // 4.5 rad/s, the right still
    s.frame.status = hal::kStatusImuValid;
    (void)f.sensors.try_push(s);
    running = f.at(k, ms);
    if (running) {
      (void)f.last_command();  // the queues drained as the I/O and telemetry threads would
      StateSample out;
      while (f.telemetry.try_pop(out)) {
      }
    }
  }
  EXPECT_FALSE(running);
  EXPECT_EQ(f.cycle.fault(), Fault::kEstimateLost);
  EXPECT_LE(f.cycle.estimate_lost_at_s(), 2.0);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  StateSample last;
  while (f.telemetry.try_pop(last)) {
  }
  EXPECT_TRUE(last.final);
  EXPECT_EQ(last.estimate_level, static_cast<std::uint8_t>(estimation::EstimateLevel::kLost));
}

TEST(ControlCycle, ABreakWhileTrackingStopsAtOnce) {
  Fixture f;
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  hal::SensorFrame next;
  next.host_receive_ns = f.t0 + 10 * kMs;
  next.board_sample_host_ns = next.host_receive_ns;
  next.odometry_epoch = 3;
  ASSERT_TRUE(f.sensors.try_push({next, {}}));
  EXPECT_FALSE(f.at(1, 10));
  EXPECT_EQ(f.cycle.fault(), Fault::kEstimateLost);
}

// docs/protocol.md, "Report age on the board's clock": no non-zero command is computed from
// a report older than run.link_degraded_s on the board's clock; the ramp ends there.
TEST(ControlCycle, LateFramesRampTheCommandToZeroAtTheDegradedThreshold) {
  ControlCycleConfig cc;  // degraded 50 ms, lost 250 ms
  // Closed form: 1 up to 25 ms, 0 from 50 ms, linear between.
  EXPECT_EQ(ControlCycle::command_scale(25 * kMs, cc), 1.0);
  EXPECT_NEAR(ControlCycle::command_scale(30 * kMs, cc), 0.8, 1e-12);
  EXPECT_NEAR(ControlCycle::command_scale(45 * kMs, cc), 0.2, 1e-12);
  EXPECT_EQ(ControlCycle::command_scale(50 * kMs, cc), 0.0);
  EXPECT_EQ(ControlCycle::command_scale(50 * kMs - 1, cc) > 0.0, true);
  EXPECT_EQ(ControlCycle::command_scale(240 * kMs, cc), 0.0);
  cc.link = {10 * kMs, 20 * kMs};
  EXPECT_NEAR(ControlCycle::command_scale(7'500'000, cc), 0.5, 1e-12);
  EXPECT_EQ(ControlCycle::command_scale(10 * kMs, cc), 0.0);
  Fixture f(cc = {});
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  const double full = f.last_command().left_rad_s;
  ASSERT_GT(full, 0.0);
  EXPECT_TRUE(f.at(1, 45));
  // Near the end of the ramp: at most a fifth of the wheel limit (10 rad/s).
  const hal::WheelCommand low = f.last_command();
  EXPECT_GT(low.left_rad_s, 0.0);
  EXPECT_LE(std::max(std::abs(low.left_rad_s), std::abs(low.right_rad_s)), 2.0 + 1e-9);
  EXPECT_TRUE(f.at(2, 50));  // degraded, not lost: tracking, but already zero
  EXPECT_EQ(f.cycle.state(), RunState::kTracking);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  EXPECT_TRUE(f.at(3, 120));
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  EXPECT_EQ(f.cycle.ramped_periods(), 3u);
}

// A backlog read late (a host read stall): its frames arrive now but were sampled long ago.
// Judged by their arrival they would look fresh; by the board's clock they are as old as they
// are, and nothing non-zero is computed from them.
TEST(ControlCycle, AFrameReceivedNowButSampledLongAgoCommandsNothing) {
  Fixture f;
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_GT(f.last_command().left_rad_s, 0.0);
  EXPECT_TRUE(f.at(1, 300));  // no report for 300 ms: lost, holding
  EXPECT_EQ(f.cycle.state(), RunState::kHolding);
  // The backlog: received at 1 000 ms, sampled at 200 ms.
  f.frame_sampled(1'000, 200);
  EXPECT_TRUE(f.at(2, 1'000));
  EXPECT_EQ(f.cycle.state(), RunState::kHolding);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  StateSample s;
  ASSERT_TRUE(f.telemetry.pop_latest(s) > 0);
  EXPECT_EQ(s.link, hal::LinkHealth::kLost);
  // Tracking, a frame received at once but sampled 60 ms before: degraded, a zero command.
  Fixture g;
  g.frame(0);
  EXPECT_TRUE(g.at(0, 0));
  g.frame_sampled(10, -50);
  EXPECT_TRUE(g.at(1, 10));
  EXPECT_EQ(g.cycle.state(), RunState::kTracking);
  EXPECT_EQ(g.last_command().left_rad_s, 0.0);
  ASSERT_TRUE(g.telemetry.pop_latest(s) > 0);
  EXPECT_EQ(s.link, hal::LinkHealth::kDegraded);
  // The next fresh report resumes: a non-zero command from a report 2 ms old.
  g.frame_sampled(20, 18);
  EXPECT_TRUE(g.at(2, 20));
  EXPECT_GT(g.last_command().left_rad_s, 0.0);
}

TEST(ControlCycle, ARefusedBoardEndsTheRun) {
  std::atomic<bool> refused{false};
  ControlCycleConfig cc;
  cc.link_refused = &refused;
  Fixture f(cc);
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  refused = true;
  EXPECT_FALSE(f.at(1, 10));
  EXPECT_EQ(f.cycle.fault(), Fault::kLinkRefused);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
}

TEST(ControlCycle, ALinkThatStaysLostEndsTheRun) {
  ControlCycleConfig cc;
  cc.max_outage_ns = 500 * kMs;
  Fixture f(cc);
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_TRUE(f.at(1, 300));  // lost at 300 ms
  EXPECT_TRUE(f.at(2, 700));
  EXPECT_FALSE(f.at(3, 900));  // 600 ms > 500 ms
  EXPECT_EQ(f.cycle.state(), RunState::kFault);
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
}

TEST(ControlCycle, StopRequestCommandsZero) {
  Fixture f;
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  f.cycle.request_stop();
  EXPECT_FALSE(f.at(1, 10));
  EXPECT_EQ(f.cycle.state(), RunState::kDone);
  EXPECT_TRUE(f.cycle.stopped_by_request());
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
}

TEST(ControlCycle, CompletesAfterTheReferenceAndSettling) {
  ControlCycleConfig cc;
  cc.settle_s = 0.5;
  Fixture f(cc);
  std::uint64_t k = 0;
  bool running = true;
  std::int64_t ms = 0;
  hal::WheelCommand last{};
  for (; running && ms < 10'000; ms += 10) {
    f.frame(ms, static_cast<std::uint64_t>(ms) * 1000);
    running = f.at(k++, ms);
    f.commands.pop_latest(last);  // the I/O thread's part
    StateSample s;
    f.telemetry.pop_latest(s);
  }
  EXPECT_FALSE(running);
  EXPECT_EQ(f.cycle.state(), RunState::kDone);
  EXPECT_FALSE(f.cycle.stopped_by_request());
  EXPECT_NEAR(static_cast<double>(ms - 10) * 1e-3, 5.5, 0.011);
  EXPECT_EQ(last.left_rad_s, 0.0);
  EXPECT_EQ(last.right_rad_s, 0.0);
  EXPECT_EQ(f.commands.drops(), 0u);
}

// A held period does not control, but the robot goes on being measured: its sample (the CSV
// row) shows the newest frame's wheel speeds and pose, not the last tracking period's repeated.
// Here the wheels turn at 178 counts per 10 ms (3.994 rad/s) until an e-stop, roll on for one
// more frame, then stand: the held rows say 3.994, then 0, and the pose where it stopped.
TEST(ControlCycle, AHeldPeriodLogsTheRobotAsTheNewestFrameMeasuresIt) {
  rt::SpscQueue<OperatorCommand> operator_commands(16);
  ControlCycleConfig cc;
  cc.operator_commands = &operator_commands;
  Fixture f(cc);
  constexpr std::int64_t kStep = 178;                                     // counts per 10 ms
  const double rad_s = kStep * 2.0 * std::numbers::pi / 28000.0 / 0.010;  // 3.994
  std::int64_t counts = 0;
  std::uint32_t sequence = 0;
  std::uint64_t k = 0;
  StateSample s;
  auto period = [&](std::int64_t ms) {
    SensorSample in;
    in.frame.sequence = ++sequence;
    in.frame.host_receive_ns = f.t0 + ms * kMs;
    in.frame.board_sample_host_ns = in.frame.host_receive_ns;
    in.frame.mcu_time_us = static_cast<std::uint64_t>(ms) * 1000;
    in.frame.left_counts = in.frame.right_counts = counts;
    ASSERT_TRUE(f.sensors.try_push(in));
    ASSERT_TRUE(f.at(k++, ms));
    (void)f.last_command();
    ASSERT_TRUE(f.telemetry.pop_latest(s) > 0);
  };
  std::int64_t ms = 0;
  for (; ms < 500; ms += 10, counts += kStep) {
    period(ms);
  }
  ASSERT_EQ(s.run_state, static_cast<std::uint8_t>(RunState::kTracking));
  EXPECT_NEAR(s.record.wheel_measured.left_rad_s, rad_s, 1e-9);
  const double t_held = s.record.t_s;
  OperatorCommand estop;
  estop.kind = OperatorCommandKind::kEStop;
  estop.arrival_ns = f.t0 + ms * kMs;
  ASSERT_TRUE(operator_commands.try_push(estop));
  period(ms);  // the e-stop's period: the frame still shows the wheels turning
  ASSERT_EQ(s.run_state, static_cast<std::uint8_t>(RunState::kEStopped));
  EXPECT_NEAR(s.record.wheel_measured.left_rad_s, rad_s, 1e-9);
  const std::int64_t stopped_at = counts;  // the robot stands from here on
  for (ms += 10; ms < 700; ms += 10) {
    period(ms);
    ASSERT_EQ(s.run_state, static_cast<std::uint8_t>(RunState::kEStopped));
    EXPECT_EQ(s.record.wheel_measured.left_rad_s, 0.0) << ms;
    EXPECT_EQ(s.record.wheel_measured.right_rad_s, 0.0) << ms;
    EXPECT_EQ(s.record.wheel_command.left_rad_s, 0.0);
    EXPECT_EQ(s.sensor_sequence, sequence) << "the newest frame's";
    EXPECT_EQ(s.record.t_s, t_held);  // the reference is held
  }
  // The pose is where the counts put it: straight ahead by the wheel's arc.
  const double x = static_cast<double>(stopped_at) * 2.0 * std::numbers::pi / 28000.0 * 0.0475;
  EXPECT_NEAR(s.record.estimate.x_m, x, 1e-9);
  EXPECT_NEAR(s.record.truth.x_m, x, 1e-9);  // no truth: the log's fallback, the estimate
  EXPECT_NEAR(s.record.error.x_m, s.record.reference.x_m - x, 1e-9);
  EXPECT_FALSE(s.saturated);  // a zero command is not saturated
}

// The final sample is of the period that ended the run, with its cycle number and its
// newest frame, not a copy of the previous period's.
TEST(ControlCycle, TheFinalSampleIsOfThePeriodThatEndedTheRun) {
  Fixture f;
  StateSample s;
  std::uint64_t k = 0;
  for (std::int64_t ms = 0; ms < 100; ms += 10) {
    SensorSample in;
    in.frame.sequence = static_cast<std::uint32_t>(k + 1);
    in.frame.host_receive_ns = f.t0 + ms * kMs;
    in.frame.board_sample_host_ns = in.frame.host_receive_ns;
    in.frame.mcu_time_us = static_cast<std::uint64_t>(ms) * 1000;
    ASSERT_TRUE(f.sensors.try_push(in));
    ASSERT_TRUE(f.at(k++, ms));
    ASSERT_TRUE(f.telemetry.pop_latest(s) > 0);
    EXPECT_FALSE(s.final);
  }
  SensorSample in;
  in.frame.sequence = 99;
  in.frame.host_receive_ns = f.t0 + 100 * kMs;
  in.frame.board_sample_host_ns = in.frame.host_receive_ns;
  in.frame.mcu_time_us = 100'000;
  ASSERT_TRUE(f.sensors.try_push(in));
  f.cycle.request_stop();
  EXPECT_FALSE(f.at(k, 100));
  ASSERT_TRUE(f.telemetry.pop_latest(s) > 0);
  EXPECT_TRUE(s.final);
  EXPECT_EQ(s.cycle, k);
  EXPECT_EQ(s.sensor_sequence, 99u);
  EXPECT_TRUE(s.stop_requested);
  // A link lost for good: the final sample is the period that gave up, not the last held one.
  ControlCycleConfig cc;
  cc.max_outage_ns = 500 * kMs;
  Fixture g(cc);
  g.frame(0);
  EXPECT_TRUE(g.at(0, 0));
  EXPECT_TRUE(g.at(1, 300));  // lost
  EXPECT_TRUE(g.at(2, 700));
  EXPECT_FALSE(g.at(3, 900));
  std::vector<StateSample> all;
  while (g.telemetry.try_pop(s)) {
    all.push_back(s);
  }
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[2].cycle, 2u);
  EXPECT_TRUE(all[3].final);
  EXPECT_EQ(all[3].cycle, 3u);
  EXPECT_EQ(all[3].fault, static_cast<std::uint8_t>(Fault::kLinkLost));
}

}  // namespace
}  // namespace ddmr::runtime
