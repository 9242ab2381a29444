#include "ddmr/runtime/run_session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/runtime/hal_backends.hpp"

namespace ddmr::runtime {
namespace {

scenario::Scenario short_run() {
  scenario::Scenario s = config::load_scenario(DDMR_SOURCE_DIR "/tests/data/short-run.yaml");
  s.run.telemetry_queue = 16;  // a dead consumer fills it within a fraction of a second
  return s;
}

RunOptions quiet_options() {
  RunOptions o;
  o.realtime = false;
  o.status_out = nullptr;
  return o;
}

// A DDS stand-in that throws on its Nth robot-state sample.
class ThrowingSink final : public TelemetrySink {
 public:
  explicit ThrowingSink(int throw_at) : throw_at_(throw_at) {}
  void on_state(const StateSample&, double) override {
    if (++states_ == throw_at_) {
      throw std::runtime_error("participant lost: the DDS domain went away");
    }
  }
  void on_loop_stats(const LoopReport&) override {}
  void on_event(EventKind, const std::string&) override {}
  [[nodiscard]] std::uint64_t dropped() const noexcept override { return 0; }

 private:
  int throw_at_;
  int states_ = 0;
};

TEST(RunSession, TheControlLoopOutlivesATelemetryThreadThatThrows) {
  // Without the guard, the exception escapes the telemetry thread's body: std::terminate,
  // and this test dies of SIGABRT with the robot mid-trajectory.
  ThrowingSink sink(50);  // 0.5 s into the run
  RunOptions o = quiet_options();
  o.sink = &sink;
  const RunOutcome out = run_session(short_run(), o, nullptr);
  EXPECT_EQ(out.state, RunState::kDone);  // the trajectory was tracked to its end
  EXPECT_FALSE(out.stopped_by_request);
  EXPECT_TRUE(out.io_failure.empty()) << out.io_failure;
  // The telemetry worker gave up the sink (or, had the exception escaped the worker, the
  // thread's guard caught it): either way the summary says when telemetry stopped and why.
  EXPECT_EQ(out.telemetry_stopped.rfind("telemetry stopped at t = ", 0), 0u)
      << out.telemetry_stopped;
  EXPECT_NE(out.telemetry_stopped.find("participant lost: the DDS domain went away"),
            std::string::npos)
      << out.telemetry_stopped;
}

// Counts what it is sent; throws on its Nth state sample when asked (throw_at > 0).
class CountingSink final : public TelemetrySink {
 public:
  explicit CountingSink(int throw_at = 0) : throw_at_(throw_at) {}
  void on_state(const StateSample& s, double) override {
    if (s.final) {
      ++finals;
      return;
    }
    if (++states == throw_at_) {
      throw std::runtime_error("error writing run.mcap: No space left on device");
    }
  }
  void on_loop_stats(const LoopReport&) override { ++stats; }
  void on_event(EventKind, const std::string&) override { ++events; }
  [[nodiscard]] std::uint64_t dropped() const noexcept override { return 0; }
  int states = 0;
  int finals = 0;
  int stats = 0;
  int events = 0;

 private:
  int throw_at_;
};

TEST(RunSession, TheRecorderIsSentEverySampleTheSinkEveryNth) {
  CountingSink dds;
  CountingSink recorder;
  RunOptions o = quiet_options();
  o.sink = &dds;
  o.state_every_n = 5;
  o.recorder = &recorder;
  const RunOutcome out = run_session(short_run(), o, nullptr);
  EXPECT_EQ(out.state, RunState::kDone);
  EXPECT_GT(recorder.states, 100);  // 5 s at 100 Hz
  EXPECT_EQ(dds.states, (recorder.states + 4) / 5);
  EXPECT_EQ(recorder.finals, 1);  // the run's final state, to both
  EXPECT_EQ(dds.finals, 1);
  EXPECT_GE(recorder.events, 2);  // started, completed
  EXPECT_EQ(recorder.events, dds.events);
  EXPECT_GE(recorder.stats, 1);  // at least the last statistics
  EXPECT_TRUE(out.recording_stopped.empty()) << out.recording_stopped;
}

TEST(RunSession, ARecorderThatThrowsIsGivenUpAloneAndTheRunGoesOn) {
  CountingSink dds;
  CountingSink recorder(50);  // a full disk 0.5 s into the run
  RunOptions o = quiet_options();
  o.sink = &dds;
  o.recorder = &recorder;
  const RunOutcome out = run_session(short_run(), o, nullptr);
  EXPECT_EQ(out.state, RunState::kDone);
  EXPECT_EQ(out.recording_stopped.rfind("recording stopped at t = ", 0), 0u)
      << out.recording_stopped;
  EXPECT_NE(out.recording_stopped.find("No space left on device"), std::string::npos);
  EXPECT_TRUE(out.telemetry_stopped.empty()) << out.telemetry_stopped;  // DDS went on
  EXPECT_EQ(recorder.states, 50);
  EXPECT_EQ(recorder.finals, 0);
  EXPECT_GT(dds.states, 100);
  EXPECT_EQ(dds.finals, 1);
}

// A DDS stand-in that keeps the events.
class EventSink final : public TelemetrySink {
 public:
  void on_state(const StateSample&, double) override {}
  void on_loop_stats(const LoopReport&) override {}
  void on_event(EventKind kind, const std::string& text) override {
    events.emplace_back(kind, text);
  }
  [[nodiscard]] std::uint64_t dropped() const noexcept override { return 0; }
  std::vector<std::pair<EventKind, std::string>> events;
};

// The filter's estimate health end to end (issue 26 item 2): a push of 0.2 rad that the wheels
// slid through is an "estimate degraded" event naming it, and the summary's estimate health.
TEST(RunSession, APushIsAnEstimateDegradedEventAndInTheSummary) {
  scenario::Scenario s = short_run();
  s.estimator.kind = estimation::EstimatorConfig::Kind::kFilter;
  s.estimator.rest_s = 0.5;
  s.realistic.push_at_s = 2.0;  // on the simulated board's clock, the rest included
  s.realistic.push_turn_rad = 0.2;
  EventSink sink;
  RunOptions o = quiet_options();
  o.sink = &sink;
  const RunOutcome out = run_session(s, o, nullptr);
  EXPECT_EQ(out.state, RunState::kDone);
  const auto degraded = std::find_if(sink.events.begin(), sink.events.end(), [](const auto& e) {
    return e.first == EventKind::kEstimateDegraded;
  });
  ASSERT_NE(degraded, sink.events.end());
  EXPECT_NE(degraded->second.find("a push"), std::string::npos) << degraded->second;
  EXPECT_NE(degraded->second.find("unobservable"), std::string::npos) << degraded->second;
  EXPECT_EQ(out.summary.estimate_health.level, estimation::EstimateLevel::kDegraded);
  EXPECT_EQ(out.summary.estimate_health.reason, estimation::EstimateReason::kHeadingJumped);
  EXPECT_NEAR(out.summary.estimate_health.heading_jump_rad, 0.2, 0.02);
}

// The simulated board, whose read throws after a number of frames (a driver bug, a
// std::bad_alloc); what is written to it after that is kept for the test.
struct AfterTheThrow {
  std::atomic<bool> threw{false};
  std::mutex mutex;
  std::vector<hal::WheelCommand> commands;
};
AfterTheThrow g_after;

class ThrowingLink final : public hal::RobotLink {
 public:
  ThrowingLink(std::unique_ptr<hal::RobotLink> inner, int frames)
      : inner_(std::move(inner)), frames_left_(frames) {}
  bool open(std::string& error) override { return inner_->open(error); }
  bool read_sensor(hal::SensorFrame& frame, std::int64_t timeout_ns) override {
    if (!inner_->read_sensor(frame, timeout_ns)) {
      return false;
    }
    if (--frames_left_ == 0) {
      g_after.threw = true;
      throw std::runtime_error("the port driver failed");
    }
    return true;
  }
  bool read_ground_truth(hal::GroundTruth& truth) const noexcept override {
    return inner_->read_ground_truth(truth);
  }
  bool write_command(const hal::WheelCommand& command) override {
    if (g_after.threw) {
      const std::lock_guard<std::mutex> lock(g_after.mutex);
      g_after.commands.push_back(command);
    }
    return inner_->write_command(command);
  }
  [[nodiscard]] hal::LinkCounters counters() const noexcept override { return inner_->counters(); }
  [[nodiscard]] hal::LinkStatus status(std::int64_t now_ns) const noexcept override {
    return inner_->status(now_ns);
  }
  void close() override { inner_->close(); }
  [[nodiscard]] std::string_view name() const noexcept override { return inner_->name(); }

 private:
  std::unique_ptr<hal::RobotLink> inner_;
  int frames_left_;
};

TEST(RunSession, AnIoThreadThatThrowsStopsTheRunSafely) {
  RunOptions o = quiet_options();
  o.make_link = [](const LinkSettings& s) -> std::unique_ptr<hal::RobotLink> {
    return std::make_unique<ThrowingLink>(make_link(s), 100);  // 1 s into the run, moving
  };
  const RunOutcome out = run_session(short_run(), o, nullptr);
  ASSERT_TRUE(g_after.threw);
  EXPECT_EQ(out.io_failure.rfind("the I/O thread stopped at t = ", 0), 0u) << out.io_failure;
  EXPECT_NE(out.io_failure.find("the port driver failed"), std::string::npos) << out.io_failure;
  // The run stopped (not 5 s of tracking blind) and the wheels were commanded to zero
  // first thing: by the failed thread itself, before the link was closed.
  EXPECT_NE(out.state, RunState::kTracking);
  EXPECT_LT(out.loop.cycles, 400u);
  const std::lock_guard<std::mutex> lock(g_after.mutex);
  ASSERT_FALSE(g_after.commands.empty());
  EXPECT_EQ(g_after.commands.front().left_rad_s, 0.0);
  EXPECT_EQ(g_after.commands.front().right_rad_s, 0.0);
}

}  // namespace
}  // namespace ddmr::runtime
