#include "ddmr/runtime/control_cycle.hpp"

#include <gtest/gtest.h>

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
  estimation::OdometryEstimator estimator{{0.0475, 0.3}, {28000.0, -1.0}};
  loop::TrackingStep tracking{reference, controller, estimator, {{0.0475, 0.3}, 10.0}};
  rt::SpscQueue<hal::SensorFrame> sensors{16};
  rt::SpscQueue<hal::WheelCommand> commands{16};
  rt::SpscQueue<StateSample> telemetry{16};
  ControlCycle cycle;
  std::int64_t t0 = 1'000 * kMs;

  explicit Fixture(ControlCycleConfig cc = {})
      : cycle(tracking, sensors, commands, telemetry, cc) {}

  bool at(std::uint64_t k, std::int64_t ms) {
    return cycle({k, t0 + ms * kMs, t0 + ms * kMs, 10 * kMs});
  }
  void frame(std::int64_t received_ms, std::uint64_t mcu_us = 0) {
    hal::SensorFrame f;
    f.host_receive_ns = t0 + received_ms * kMs;
    f.mcu_time_us = mcu_us;
    (void)sensors.try_push(f);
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
  StateSample s;
  ASSERT_TRUE(f.telemetry.try_pop(s));
  EXPECT_EQ(s.link, hal::LinkHealth::kOk);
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

TEST(ControlCycle, LostLinkCommandsZeroHoldsAndResumesAfterAFreshSession) {
  Fixture f;  // lost after 250 ms
  f.frame(0);
  EXPECT_TRUE(f.at(0, 0));
  EXPECT_TRUE(f.at(1, 100));
  EXPECT_NE(f.last_command().left_rad_s, 0.0);
  StateSample s;
  f.telemetry.pop_latest(s);
  EXPECT_EQ(s.link, hal::LinkHealth::kDegraded);  // 100 ms without a frame
  const double t_before = f.cycle.trajectory_time_s();
  EXPECT_TRUE(f.at(2, 260));  // lost: hold
  EXPECT_EQ(f.cycle.state(), RunState::kHolding);
  EXPECT_EQ(f.cycle.fault(), Fault::kLinkLost);
  EXPECT_EQ(f.cycle.link_faults(), 1u);
  hal::WheelCommand c = f.last_command();
  EXPECT_EQ(c.left_rad_s, 0.0);
  EXPECT_EQ(c.right_rad_s, 0.0);
  EXPECT_TRUE(f.at(3, 1000));  // still nothing: still zero
  EXPECT_EQ(f.last_command().left_rad_s, 0.0);
  // The link comes back in a new session (the board rebooted): tracking resumes, the
  // reference clock did not run during the outage.
  hal::SensorFrame back;
  back.host_receive_ns = f.t0 + 1005 * kMs;
  back.session = 7;
  back.left_counts = 123;  // restarted counters: must not look like motion
  ASSERT_TRUE(f.sensors.try_push(back));
  EXPECT_TRUE(f.at(4, 1010));
  EXPECT_EQ(f.cycle.state(), RunState::kTracking);
  EXPECT_LT(f.cycle.trajectory_time_s() - t_before, 0.2);
  f.telemetry.pop_latest(s);
  EXPECT_NEAR(s.record.estimate.x_m, 0.0, 0.05);  // no jump from the counter restart
  EXPECT_NE(f.last_command().left_rad_s, 0.0);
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

}  // namespace
}  // namespace ddmr::runtime
