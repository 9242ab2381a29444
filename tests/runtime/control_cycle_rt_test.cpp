// The control thread's contract, measured: after start-up the control cycle makes no heap
// allocation, takes no mutex and takes no minor page fault, and its only system call is its
// wake-up (one clock_nanosleep a period on the timer; futex waits on the sensor-released
// cycle, which also makes no sleep and hands nothing back through the kernel), over 10^5
// cycles of the real PeriodicLoop on the real (SCHED_FIFO when permitted) control thread,
// with operator commands (pause, resume, e-stop, reset, heartbeats) arriving throughout. The
// timer-released test runs with the MCAP recording on (`ddmr run --mcap`): a real telemetry
// worker drains the state samples and records every one, beside the measured thread.

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "../support/rt_probe.hpp"
#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/controller_factory.hpp"
#include "ddmr/recording/mcap_recorder.hpp"
#include "ddmr/rt/process_setup.hpp"
#include "ddmr/rt/rt_thread.hpp"
#include "ddmr/rt/wake_signal.hpp"
#include "ddmr/runtime/control_cycle.hpp"
#include "ddmr/runtime/telemetry_worker.hpp"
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
  rt::LatencyHistogram frame_age(100'000);  // as run_session records it
  cc.frame_age = &frame_age;
  cc.operator_commands = &operator_commands;
  cc.operator_outcomes = &outcomes;
  cc.operator_heartbeat_ns = 1'000'000'000;         // the deadman on: heartbeats keep it released
  cc.unsecured_commands = UnsecuredCommands::kAll;  // the script's resets and resumes are taken
  ControlCycle cycle(tracking, sensors, commands, telemetry, cc);
  rt::PeriodicLoop loop({50'000, rt::OverrunPolicy::kSkipKeepPhase, 10000});  // 20 kHz
  rt::ProcessSetup process({true, false});

  // The telemetry thread, recording (as `ddmr run --mcap` does): every sample to the MCAP file.
  const std::string mcap_path =
      (std::filesystem::temp_directory_path() / ("ddmr_rt_" + std::to_string(::getpid()) + ".mcap"))
          .string();
  recording::RecorderConfig rc;
  rc.period_ns = 50'000;
  recording::McapRecorder recorder(mcap_path, rc);
  TelemetryWorkerConfig tc;
  tc.status_period_s = 0.0;
  tc.status_out = nullptr;
  tc.recorder = &recorder;
  TelemetryWorker telemetry_worker(telemetry, loop, curve, tc);
  std::atomic<bool> control_done{false};
  std::thread telemetry_thread([&] { telemetry_worker.run(control_done); });

  std::atomic<bool> done{false};
  std::thread feeder([&] {  // the I/O thread's side: frames in, commands and samples out
    SensorSample sample_in;
    hal::SensorFrame& f = sample_in.frame;
    sample_in.truth.valid = true;  // as the simulated board's: the log path is exercised too
    hal::WheelCommand c;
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
      f.board_sample_host_ns = f.host_receive_ns;
      sample_in.truth.sequence = f.sequence;
      (void)sensors.try_push(sample_in);
      while (commands.try_pop(c)) {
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
  control_done = true;
  telemetry_thread.join();
  recorder.close();
  std::filesystem::remove(mcap_path);

  ASSERT_EQ(loop.cycles(), kWarmup + kMeasured + 1) << "the cycle stopped early";
  EXPECT_TRUE(telemetry_worker.recorder_error().empty()) << telemetry_worker.recorder_error();
  // Every sample the telemetry thread took is a row of the recording (the rest, if it fell
  // behind, the queue dropped and counted: never waited for).
  EXPECT_GT(telemetry_worker.samples(), 0u);
  EXPECT_EQ(recorder.rows(), telemetry_worker.samples());
  EXPECT_EQ(state_at_end, RunState::kTracking);
  EXPECT_EQ(after.allocations - before.allocations, 0u);
  EXPECT_EQ(after.mutex_locks - before.mutex_locks, 0u);
  EXPECT_EQ(after.minor_faults - before.minor_faults, 0u);
  // The wake-up, once a period, and nothing else: kMeasured periods lie between the counts.
  EXPECT_EQ(after.sleeps - before.sleeps, kMeasured);
  EXPECT_EQ(after.futex_waits - before.futex_waits, 0u);
  EXPECT_EQ(after.other_syscalls - before.other_syscalls, 0u);
  std::printf("control thread: %s, memory %s, %llu overruns at 20 kHz\n",
              control.report().realtime ? "SCHED_FIFO" : "normal priority",
              process.memory_locked() ? "locked" : "not locked",
              static_cast<unsigned long long>(loop.overruns()));
  std::printf("recording: %u rows, %llu samples dropped by the queue\n", recorder.rows(),
              static_cast<unsigned long long>(telemetry.drops()));
}

// run.cycle: sensor. The stand-in for the I/O thread pushes a report, notifies the control
// thread and waits for the command, as io_worker.cpp does; the control thread runs the real
// ControlCycle under PeriodicLoop::run_triggered. Its only system calls are futex waits
// (about one per report; a spurious wake-up, a notify racing the wait or a hold-off can add
// one or two): no sleep, no FUTEX_WAKE or write to hand the command back, no allocation,
// lock or page fault.
TEST(ControlCycleRt, TheSensorReleasedCycleWaitsOnItsFutexAndMakesNoOtherCall) {
  constexpr std::uint64_t kWarmup = 1000;
  constexpr std::uint64_t kMeasured = 20'000;
  constexpr std::int64_t kPeriodNs = 100'000;  // the stand-in's report period, about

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
  ControlCycleConfig cc;
  rt::LatencyHistogram frame_age(100'000);  // as run_session records it
  cc.frame_age = &frame_age;
  ControlCycle cycle(tracking, sensors, commands, telemetry, cc);
  rt::PeriodicLoop loop({kPeriodNs, rt::OverrunPolicy::kSkipKeepPhase, 10000});
  rt::WakeSignal release;
  rt::ProcessSetup process({true, false});

  std::atomic<bool> done{false};
  std::uint64_t commands_back = 0;
  std::thread feeder([&] {
    SensorSample sample_in;
    hal::SensorFrame& f = sample_in.frame;
    sample_in.truth.valid = true;
    hal::WheelCommand c;
    StateSample sample;
    std::int64_t counts = 0;
    while (!done.load()) {
      f.sequence++;
      f.mcu_time_us += 100;
      counts += 3;
      f.left_counts = counts;
      f.right_counts = counts + counts / 100;
      f.status = hal::kStatusImuValid;
      f.host_receive_ns = rt::monotonic_ns();
      f.board_sample_host_ns = f.host_receive_ns;
      sample_in.truth.sequence = f.sequence;
      if (sensors.try_push(sample_in)) {
        release.notify(rt::monotonic_ns());
      }
      // As the I/O thread: wait (spinning, bounded) for the command computed from it.
      const std::int64_t wait_until = rt::monotonic_ns() + 500'000;
      while (commands.size_approx() == 0 && rt::monotonic_ns() < wait_until && !done.load()) {
        std::this_thread::yield();
      }
      while (commands.try_pop(c)) {
        ++commands_back;
      }
      while (telemetry.try_pop(sample)) {
      }
      // Pacing of this stand-in for the board's reports, not a wait on a condition.
      std::this_thread::sleep_for(std::chrono::nanoseconds(kPeriodNs));
    }
  });

  test::RtProbeCounts before{}, after{};
  std::uint64_t triggered_before = 0, triggered_after = 0;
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
        loop.run_triggered(
            // The watchdog far off (the stand-in's sleeps are not a board's clock): this
            // test is about the reports' releases.
            release, 50 * kPeriodNs, kPeriodNs / 2, [&] { return sensors.size_approx() > 0; },
            [&](const rt::CycleInfo& info) {
              if (info.index == kWarmup) {
                before = test::rt_probe_counts();
                triggered_before = loop.triggered_cycles();
              }
              const bool keep_going = cycle(info);
              if (info.index == kWarmup + kMeasured) {
                after = test::rt_probe_counts();
                triggered_after = loop.triggered_cycles();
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
  EXPECT_EQ(after.sleeps - before.sleeps, 0u);
  EXPECT_EQ(after.other_syscalls - before.other_syscalls, 0u);
  // It did wait for the reports (not only run on the watchdog): most cycles were released
  // by one, and each wait was one futex call, give or take the races above.
  EXPECT_GT(triggered_after - triggered_before, kMeasured / 2);
  EXPECT_GT(after.futex_waits - before.futex_waits, 0u);
  EXPECT_LE(after.futex_waits - before.futex_waits, 3 * kMeasured);
  EXPECT_GT(commands_back, kMeasured / 2);
  std::printf(
      "control thread: %s; %llu of %llu cycles released by a report, %llu futex waits, %llu "
      "voluntary context switches\n",
      control.report().realtime ? "SCHED_FIFO" : "normal priority",
      static_cast<unsigned long long>(triggered_after - triggered_before),
      static_cast<unsigned long long>(kMeasured),
      static_cast<unsigned long long>(after.futex_waits - before.futex_waits),
      static_cast<unsigned long long>(after.voluntary_switches - before.voluntary_switches));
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
  // 4 MiB of fresh pages, from the kernel (the heap may hold pages an earlier test freed,
  // already faulted in): faulted in when touched, or at once by mlockall(MCL_FUTURE) if an
  // earlier test locked memory. Either way this thread takes the faults.
  constexpr std::size_t kBytes = 1 << 22;
  void* fresh = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(fresh, MAP_FAILED);
  auto* touch = static_cast<volatile char*>(fresh);
  for (std::size_t i = 0; i < kBytes; i += 4096) {
    touch[i] = 1;
  }
  munmap(fresh, kBytes);
  const test::RtProbeCounts b = test::rt_probe_counts();
  EXPECT_GE(b.allocations - a.allocations, 2u);  // the new and the malloc
  EXPECT_EQ(b.mutex_locks - a.mutex_locks, 1u);
  EXPECT_GT(b.minor_faults - a.minor_faults, 0u);
}

TEST(ControlCycleRt, TheProbeSeesSleepsFutexWaitsAndOtherSystemCalls) {
  const test::RtProbeCounts a = test::rt_probe_counts();
  rt::sleep_until_ns(rt::monotonic_ns() + 1000);  // one clock_nanosleep
  rt::WakeSignal signal;
  (void)signal.wait_until(signal.generation(), rt::monotonic_ns() + 1'000'000);  // futex
  signal.notify(0);           // no waiter: no system call
  std::this_thread::yield();  // sched_yield
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const char byte = 1;
  ASSERT_EQ(write(fds[1], &byte, 1), 1);
  char in = 0;
  ASSERT_EQ(read(fds[0], &in, 1), 1);
  close(fds[0]);
  close(fds[1]);
  const test::RtProbeCounts b = test::rt_probe_counts();
  EXPECT_EQ(b.sleeps - a.sleeps, 1u);
  EXPECT_GE(b.futex_waits - a.futex_waits, 1u);
  EXPECT_EQ(b.other_syscalls - a.other_syscalls, 3u);  // yield, write, read
}

}  // namespace
}  // namespace ddmr::runtime
