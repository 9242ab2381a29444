// The control thread's contract, measured: after start-up the control cycle makes no heap
// allocation, takes no mutex and takes no minor page fault, over 10^5 cycles of the real
// PeriodicLoop on the real (SCHED_FIFO when permitted) control thread, with operator
// commands (pause, resume, e-stop, reset, heartbeats) arriving throughout.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "../support/rt_probe.hpp"
#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/controller_factory.hpp"
#include "ddmr/rt/process_setup.hpp"
#include "ddmr/rt/rt_thread.hpp"
#include "ddmr/runtime/control_cycle.hpp"
#include "ddmr/scenario/scenario_builder.hpp"

namespace ddmr::runtime {
namespace {

TEST(ControlCycleRt, NoAllocationNoMutexNoPageFaultOver100kCycles) {
  constexpr std::uint64_t kWarmup = 1000;
  constexpr std::uint64_t kMeasured = 100'000;

  // Start-up, as run_session does it.
  scenario::Scenario s = config::load_scenario(DDMR_SOURCE_DIR "/config/sim.yaml");
  std::vector<std::string> warnings;
  const auto curve = scenario::build_curve(s.trajectory, warnings);
  s.profile.kind = scenario::ProfileConfig::Kind::kPaper;  // 66 s: longer than the test
  const auto reference = scenario::build_reference(curve, s.profile, s.robot);
  const auto controller = control::make_controller(s.controller);
  estimation::OdometryEstimator estimator(s.robot, s.estimator);
  loop::TrackingStep tracking(reference, *controller, estimator,
                              {s.robot.geometry, s.robot.wheel_speed_max_rad_s, {}});
  rt::SpscQueue<SensorSample> sensors(256);
  rt::SpscQueue<hal::WheelCommand> commands(256);
  rt::SpscQueue<StateSample> telemetry(4096);
  rt::SpscQueue<OperatorCommand> operator_commands(64);
  rt::SpscQueue<CommandOutcome> outcomes(64);
  ControlCycleConfig cc;
  cc.operator_commands = &operator_commands;
  cc.operator_outcomes = &outcomes;
  cc.operator_heartbeat_ns = 1'000'000'000;  // the deadman on: heartbeats keep it released
  ControlCycle cycle(tracking, sensors, commands, telemetry, cc);
  rt::PeriodicLoop loop({50'000, rt::OverrunPolicy::kSkipKeepPhase, 10000});  // 20 kHz
  rt::ProcessSetup process({true, false});

  std::atomic<bool> done{false};
  std::thread feeder([&] {  // the I/O thread's side: frames in, commands and samples out
    SensorSample sample_in;
    hal::SensorFrame& f = sample_in.frame;
    sample_in.truth.valid = true;  // as the simulated board's: the log path is exercised too
    hal::WheelCommand c;
    StateSample sample;
    CommandOutcome outcome;
    const OperatorCommandKind script[] = {
        OperatorCommandKind::kPause, OperatorCommandKind::kResume, OperatorCommandKind::kEStop,
        OperatorCommandKind::kReset, OperatorCommandKind::kResume, OperatorCommandKind::kPause,
        OperatorCommandKind::kResume};
    std::uint32_t n = 0;
    std::int64_t counts = 0;
    while (!done.load()) {
      if (++n % 50 == 0) {  // a heartbeat every ~5 ms, a command every ~0.1 s
        OperatorCommand oc;
        oc.kind = n % 1000 == 0 ? script[(n / 1000) % std::size(script)]
                                : OperatorCommandKind::kHeartbeat;
        oc.sequence = n;
        oc.arrival_ns = rt::monotonic_ns();
        (void)operator_commands.try_push(oc);
      }
      while (outcomes.try_pop(outcome)) {
      }
      f.sequence++;
      f.mcu_time_us += 100;
      counts += 3;
      f.left_counts = counts;
      f.right_counts = counts + counts / 100;
      f.status = hal::kStatusImuValid;
      f.host_receive_ns = rt::monotonic_ns();
      sample_in.truth.sequence = f.sequence;
      (void)sensors.try_push(sample_in);
      while (commands.try_pop(c)) {
      }
      while (telemetry.try_pop(sample)) {
      }
      // Pacing of this stand-in for the I/O thread (a report every ~0.1 ms), not a wait.
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  });

  test::RtProbeCounts before{}, after{};
  RunState state_at_end = RunState::kWaitingForSensor;
  std::atomic<bool> stop{false};
  rt::ThreadSpec spec;
  spec.name = "ddmr-control";
  spec.policy = rt::SchedPolicy::kFifo;
  spec.priority = 80;
  spec.cpu = std::thread::hardware_concurrency() > 1 ? 1 : -1;
  rt::RtThread control(
      spec,
      [&] {
        loop.run(
            [&](const rt::CycleInfo& info) {
              if (info.index == kWarmup) {
                before = test::rt_probe_counts();
              }
              const bool keep_going = cycle(info);
              if (info.index == kWarmup + kMeasured) {
                after = test::rt_probe_counts();
                state_at_end = cycle.state();
                return false;
              }
              return keep_going;
            },
            stop);
      },
      false);
  control.join();
  done = true;
  feeder.join();

  ASSERT_EQ(loop.cycles(), kWarmup + kMeasured + 1) << "the cycle stopped early";
  EXPECT_EQ(state_at_end, RunState::kTracking);
  EXPECT_EQ(after.allocations - before.allocations, 0u);
  EXPECT_EQ(after.mutex_locks - before.mutex_locks, 0u);
  EXPECT_EQ(after.minor_faults - before.minor_faults, 0u);
  std::printf("control thread: %s, memory %s, %llu overruns at 20 kHz\n",
              control.report().realtime ? "SCHED_FIFO" : "normal priority",
              process.memory_locked() ? "locked" : "not locked",
              static_cast<unsigned long long>(loop.overruns()));
}

// The probe itself must see what it claims to: a test that cannot fail proves nothing.
TEST(ControlCycleRt, TheProbeSeesAllocationsAndLocks) {
  const test::RtProbeCounts a = test::rt_probe_counts();
  auto* p = new int(5);
  asm volatile("" : : "r"(p) : "memory");  // keep the compiler from eliding the pair
  delete p;
  void* m = std::malloc(100);
  asm volatile("" : : "r"(m) : "memory");
  std::free(m);
  std::mutex mutex;
  mutex.lock();
  mutex.unlock();
  std::vector<char> touch(1 << 22);  // 4 MiB of fresh pages
  for (std::size_t i = 0; i < touch.size(); i += 4096) {
    touch[i] = 1;
  }
  const test::RtProbeCounts b = test::rt_probe_counts();
  EXPECT_GE(b.allocations - a.allocations, 3u);
  EXPECT_EQ(b.mutex_locks - a.mutex_locks, 1u);
  EXPECT_GT(b.minor_faults - a.minor_faults, 0u);
}

}  // namespace
}  // namespace ddmr::runtime
