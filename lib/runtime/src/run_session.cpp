#include "ddmr/runtime/run_session.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "ddmr/control/controller_factory.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/loop/tracking_step.hpp"
#include "ddmr/rt/last_word.hpp"
#include "ddmr/rt/monotonic_clock.hpp"
#include "ddmr/rt/periodic_loop.hpp"
#include "ddmr/rt/process_setup.hpp"
#include "ddmr/rt/rt_thread.hpp"
#include "ddmr/rt/wake_signal.hpp"
#include "ddmr/runtime/hal_backends.hpp"
#include "ddmr/runtime/io_worker.hpp"
#include "ddmr/runtime/telemetry_worker.hpp"
#include "ddmr/runtime/thread_failure.hpp"
#include "ddmr/scenario/control_stack.hpp"
#include "ddmr/scenario/scenario_builder.hpp"

namespace ddmr::runtime {
namespace {

/// run.cycle: sensor: the watchdog releases the cycle 1.5 report periods (3 half periods)
/// after the last report: late enough that a report's jitter does not trip it, early enough
/// that a missing report delays the link-health rule by half a period more than the timer
/// cycle would.
constexpr std::int64_t kWatchdogHalfPeriods = 3;

/// "telemetry stopped at t = 3.20 s: <what>", for the summary.
std::string failure_line(const char* who, const ThreadFailure& f) {
  char line[64 + ThreadFailure::kTextBytes];
  std::snprintf(line, sizeof line, "%s stopped at t = %.2f s: %s", who, f.at_s(), f.what());
  return line;
}

}  // namespace

RunOutcome run_session(const scenario::Scenario& scenario, const RunOptions& options,
                       void (*on_warning)(const std::string&)) {
  const scenario::RunConfig& rc = scenario.run;
  const bool require_rt = options.require_rt || rc.require_rt;

  // --- start-up: everything that allocates happens here ---
  std::vector<std::string> curve_warnings;
  const trajectory::NurbsCurve curve = scenario::build_curve(scenario.trajectory, curve_warnings);
  const trajectory::ReferenceTable reference =
      scenario::build_reference(curve, scenario.profile, scenario.robot);
  scenario::ControlStack stack(scenario, reference);
  loop::TrackingStep& tracking = stack.tracking();
  const trajectory::ReferenceSample first = reference.sample(0.0);
  const kinematics::Pose2 start{first.x_m, first.y_m, first.theta_rad};

  rt::SpscQueue<SensorSample> sensor_queue(256);
  rt::SpscQueue<hal::WheelCommand> command_queue(256);
  rt::SpscQueue<StateSample> telemetry_queue(rc.telemetry_queue);
  rt::SpscQueue<hal::LinkStatus> status_queue(64);
  std::atomic<bool> link_refused{false};
  rt::SpscQueue<CommandOutcome> outcome_queue(64);

  ControlCycleConfig cc;
  // The run's one set of link thresholds: the control cycle alone judges the link by them.
  cc.link = {static_cast<std::int64_t>(rc.link_degraded_s * 1e9),
             static_cast<std::int64_t>(rc.link_timeout_s * 1e9)};
  cc.start_timeout_ns = static_cast<std::int64_t>(rc.start_timeout_s * 1e9);
  cc.settle_s = rc.settle_s;
  cc.max_outage_ns = static_cast<std::int64_t>(rc.max_outage_s * 1e9);
  cc.initial_pose = start;
  cc.link_refused = &link_refused;
  rt::LatencyHistogram frame_age(100'000);  // 1 us buckets up to 100 ms
  cc.frame_age = &frame_age;
  rt::LatencyHistogram report_to_command(100'000);  // the I/O thread's, IoWorkerConfig
  cc.operator_commands = options.operator_commands;
  cc.operator_outcomes = &outcome_queue;
  cc.operator_heartbeat_ns = static_cast<std::int64_t>(rc.operator_heartbeat_s * 1e9);
  cc.unsecured_commands = rc.unsecured_commands == scenario::RunConfig::UnsecuredCommands::kAll
                              ? UnsecuredCommands::kAll
                              : UnsecuredCommands::kStopOnly;
  rt::PeriodicLoopConfig lc;
  if (!(scenario.control_rate_hz <= 1000.0)) {
    throw RunError("control_rate_hz " + std::to_string(scenario.control_rate_hz) +
                   " is above the 1000 Hz that ddmr run supports (" + scenario.source + ")");
  }
  lc.period_ns = static_cast<std::int64_t>(std::llround(1e9 / scenario.control_rate_hz));
  const bool sensor_cycle = rc.cycle == scenario::RunConfig::Cycle::kSensor;
  if (sensor_cycle) {
    // The board's reports release the cycle: its rate is the control rate, and the
    // controller's gains and filters are tuned for that period, so the two must agree (the
    // loader checks the file; this catches --rate-hz and scenarios built in code).
    const bool serial = scenario.hal.backend == scenario::HalConfig::kSerial;
    const double report_hz = serial ? static_cast<double>(scenario.hal.serial_report_rate_hz)
                                    : scenario.hal.report_rate_hz;
    if (std::abs(report_hz - scenario.control_rate_hz) > 1e-9 * report_hz) {
      throw RunError(
          "run.cycle: sensor: control_rate_hz (" + std::to_string(scenario.control_rate_hz) +
          " Hz) must equal hal." + (serial ? "serial" : "simulated") + ".report_rate_hz (" +
          std::to_string(report_hz) + " Hz): the board's reports release the control cycle (" +
          scenario.source + ")");
    }
  }
  // The zero command leaves one period plus 10 ms (the way through the I/O thread and the
  // serial line) before the loss threshold, so that it is at the board within it.
  cc.zero_margin_ns = lc.period_ns + 10'000'000;
  ControlCycle cycle(tracking, sensor_queue, command_queue, telemetry_queue, cc);

  rt::PeriodicLoop loop(lc);

  TelemetryWorkerConfig tc;
  tc.csv_path = options.csv_path;
  tc.status_period_s = rc.status_period_s;
  tc.reference_duration_s = reference.duration_s();
  tc.reference_length_m = reference.length_m();
  tc.status_out = options.status_out;
  std::unique_ptr<hal::RobotLink> link_holder;
  // Whatever happens to the DDS side or the port, the last word is ready before anything
  // moves: a fatal signal (a crash in any thread, an abort) writes the serial link's zero
  // command to the port before the process dies of it (rt/include/ddmr/rt/last_word.hpp).
  std::string last_word_error;
  const bool last_word = rt::LastWord::install(last_word_error);
  auto report = [&]() {
    LoopReport lr;
    lr.cycles = loop.cycles();
    lr.sensor_cycle = sensor_cycle;
    lr.triggered_cycles = loop.triggered_cycles();
    lr.overruns = loop.overruns();
    lr.exec_overruns = loop.exec_overruns();
    lr.wake_p50_us = loop.wake_latency().percentile_us(0.5);
    lr.wake_p99_us = loop.wake_latency().percentile_us(0.99);
    lr.wake_p999_us = loop.wake_latency().percentile_us(0.999);
    lr.wake_max_us = static_cast<double>(loop.wake_latency().max_ns()) / 1e3;
    lr.exec_p50_us = loop.exec_time().percentile_us(0.5);
    lr.exec_p99_us = loop.exec_time().percentile_us(0.99);
    lr.exec_max_us = static_cast<double>(loop.exec_time().max_ns()) / 1e3;
    lr.frame_age_p50_us = frame_age.percentile_us(0.5);
    lr.frame_age_p99_us = frame_age.percentile_us(0.99);
    lr.frame_age_max_us = static_cast<double>(frame_age.max_ns()) / 1e3;
    lr.report_to_command_p50_us = report_to_command.percentile_us(0.5);
    lr.report_to_command_p99_us = report_to_command.percentile_us(0.99);
    lr.report_to_command_p999_us = report_to_command.percentile_us(0.999);
    lr.report_to_command_max_us = static_cast<double>(report_to_command.max_ns()) / 1e3;
    lr.sensor_drops = sensor_queue.drops();
    lr.command_drops = command_queue.drops();
    lr.telemetry_drops = telemetry_queue.drops();
    lr.dds_drops = options.sink != nullptr ? options.sink->dropped() : 0;
    lr.periods_without_frame = cycle.periods_without_frame();
    lr.link_faults = cycle.link_faults();
    lr.ramped_periods = cycle.ramped_periods();
    if (link_holder) {
      lr.link = link_holder->counters();
    }
    return lr;
  };
  tc.sink = options.sink;
  tc.state_every_n = options.state_every_n;
  tc.loop_stats = report;
  tc.link_status = &status_queue;
  tc.operator_outcomes = &outcome_queue;
  TelemetryWorker telemetry(telemetry_queue, loop, curve, tc);

  link_holder = options.make_link != nullptr ? options.make_link({scenario, start})
                                             : make_link({scenario, start});
  hal::RobotLink* link = link_holder.get();
  std::string link_error;
  if (!link->open(link_error)) {
    throw RunError("cannot open the " + std::string(link->name()) + " link: " + link_error);
  }
  rt::WakeSignal release;
  IoWorkerConfig ic;
  ic.release = sensor_cycle ? &release : nullptr;
  ic.report_to_command = &report_to_command;
  IoWorker io(*link, sensor_queue, command_queue, &status_queue, &link_refused, ic);
  // A report later than this releases the cycle anyway (the watchdog), so that the link's
  // health is judged and the command ramped down as the timer cycle would. Releases are at
  // least half a period apart: the reports buffered while the host was held up come out of
  // the port together, and one cycle each, a few microseconds apart, would feed the
  // controller a burst of stale frames at dt ~ 0 (a derivative kick per frame, seen with
  // SIGSTOP; docs/benchmarks.md, section 5, measures the hold-up case with this rule).
  const std::int64_t watchdog_ns = lc.period_ns * kWatchdogHalfPeriods / 2;

  // Memory is locked before the threads start, so that their stacks are locked too.
  rt::ProcessSetup process(
      {rc.lock_memory && options.realtime, rc.hold_cpu_dma_latency && options.realtime});
  RunOutcome outcome;
  outcome.memory_locked = process.memory_locked();
  std::string warning;
  for (const auto& w : process.warnings()) {
    warning += (warning.empty() ? "" : "; ") + w;
  }
  if (!last_word) {
    warning += (warning.empty() ? "" : "; ") + last_word_error;
  }
  if (require_rt && rc.lock_memory && !process.memory_locked()) {
    throw RunError("real-time set-up required (--require-rt) but refused: " + warning);
  }

  // --- the threads ---
  std::atomic<bool> control_done{false};
  std::atomic<bool> io_stop{false};
  std::atomic<bool> loop_stop{false};
  rt::ThreadSpec control_spec;
  control_spec.name = "ddmr-control";
  control_spec.policy = options.realtime ? rt::SchedPolicy::kFifo : rt::SchedPolicy::kOther;
  control_spec.priority = options.realtime ? rc.control_priority : 0;
  control_spec.cpu =
      options.realtime && rc.control_cpu < static_cast<int>(std::thread::hardware_concurrency())
          ? rc.control_cpu
          : -1;
  std::atomic<bool> go{false};
  rt::RtThread control_thread(
      control_spec,
      [&] {
        const rt::LastWord::ThreadStack signal_stack;  // a stack overflow still says its word
        while (!go.load(std::memory_order_acquire)) {
          std::this_thread::yield();
        }
        if (sensor_cycle) {
          loop.run_triggered(
              release, watchdog_ns, lc.period_ns / 2,
              [&] { return sensor_queue.size_approx() > 0; }, cycle, loop_stop);
        } else {
          loop.run(cycle, loop_stop);
        }
        control_done.store(true, std::memory_order_release);
      },
      require_rt);
  outcome.realtime = control_thread.report().realtime;
  if (!control_thread.report().warning.empty()) {
    warning = control_thread.report().warning + (warning.empty() ? "" : "; " + warning);
  }
  outcome.rt_warning = warning;
  if (!warning.empty() && on_warning != nullptr) {
    on_warning(warning);
  }
  rt::ThreadSpec io_spec;
  io_spec.name = "ddmr-io";
  // The I/O thread feeds the control thread: real-time too when permitted, below it. If
  // refused it runs at normal priority; the control thread's report already said why.
  io_spec.policy = options.realtime ? rt::SchedPolicy::kFifo : rt::SchedPolicy::kOther;
  io_spec.priority = options.realtime ? std::max(1, rc.control_priority - 10) : 0;
  // Neither body lets an exception escape: std::terminate would abort the process with the
  // wheels at their last command. The time of a failure is the trajectory's.
  const auto trajectory_s = [&cycle] { return cycle.trajectory_time_s(); };
  ThreadFailure io_failure;
  ThreadFailure telemetry_failure;
  rt::RtThread io_thread(
      io_spec,
      [&] {
        const rt::LastWord::ThreadStack signal_stack;
        if (!io_failure.guard([&] { io.run(io_stop); }, trajectory_s)) {
          // The link is in a state nobody knows: one zero command if it takes it (the
          // control thread's zeros have no way out any more); the main thread stops the run.
          (void)io_failure.guard(
              [&] {
                hal::WheelCommand zero;
                (void)link->write_command(zero);
              },
              trajectory_s);
        }
      },
      false);
  rt::ThreadSpec telemetry_spec;
  telemetry_spec.name = "ddmr-telemetry";
  // A failed telemetry thread just ends: the control loop goes on, its samples, link
  // statuses and operator answers counted as queue drops, never waited for.
  rt::RtThread telemetry_thread(
      telemetry_spec,
      [&] {
        const rt::LastWord::ThreadStack signal_stack;
        (void)telemetry_failure.guard([&] { telemetry.run(control_done); }, trajectory_s);
      },
      false);
  go.store(true, std::memory_order_release);

  // The main thread watches for a stop signal, and for an I/O thread that is gone.
  while (!control_done.load(std::memory_order_acquire)) {
    if ((options.stop_signal != nullptr && options.stop_signal->load(std::memory_order_relaxed)) ||
        telemetry.status_output_failed() || io_failure.failed()) {
      cycle.request_stop();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  control_thread.join();
  // The I/O thread sends what is still queued (the control thread's final zero) and a
  // zero of its own before it returns.
  io_stop.store(true, std::memory_order_release);
  io_thread.join();
  telemetry_thread.join();
  outcome.link_status = link->status(rt::monotonic_ns());
  link->close();

  outcome.state = cycle.state();
  outcome.fault = cycle.fault();
  outcome.stopped_by_request = cycle.stopped_by_request();
  outcome.stopped_by_operator = cycle.stopped_by_operator();
  outcome.status_output_failed = telemetry.status_output_failed();
  outcome.summary = telemetry.summary();
  outcome.ground_truth = telemetry.had_truth();
  outcome.summary.controller = std::string(stack.controller().name());
  outcome.summary.plant = std::string(link->name());
  outcome.summary.rate_hz = scenario.control_rate_hz;
  outcome.loop = report();
  outcome.estimate_lost_at_s = cycle.estimate_lost_at_s();
  outcome.loop.link_status = outcome.link_status;
  if (telemetry_failure.failed()) {
    outcome.telemetry_stopped = failure_line("telemetry", telemetry_failure);
  }
  if (io_failure.failed()) {
    outcome.io_failure = failure_line("the I/O thread", io_failure);
  }
  if (!options.csv_path.empty()) {
    // The loop's histograms beside the log, for the report's latency figure.
    std::string path = options.csv_path;
    if (path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0) {
      path.resize(path.size() - 4);
    }
    if (std::FILE* f = std::fopen((path + ".latency.csv").c_str(), "w"); f != nullptr) {
      std::fprintf(f, "bucket_us,wake_count,exec_count\n");
      const auto& wake = loop.wake_latency();
      const auto& exec = loop.exec_time();
      std::size_t last = 0;
      for (std::size_t i = 0; i <= wake.bucket_count(); ++i) {
        if (wake.bucket(i) != 0 || exec.bucket(i) != 0)
          last = i;
      }
      for (std::size_t i = 0; i <= last; ++i) {
        std::fprintf(f, "%zu,%llu,%llu\n", i, static_cast<unsigned long long>(wake.bucket(i)),
                     static_cast<unsigned long long>(exec.bucket(i)));
      }
      if (last < wake.bucket_count()) {
        std::fprintf(f, "%zu,%llu,%llu\n", wake.bucket_count(),
                     static_cast<unsigned long long>(wake.overflow()),
                     static_cast<unsigned long long>(exec.overflow()));
      }
      std::fclose(f);
    }
  }
  if (!telemetry.csv_ok()) {
    throw RunError("error writing " + options.csv_path);
  }
  return outcome;
}

void print_loop_report(std::FILE* out, const LoopReport& r) {
  if (r.sensor_cycle) {
    std::fprintf(out,
                 "cycle                 sensor: %llu released by a report, %llu by the watchdog\n",
                 static_cast<unsigned long long>(r.triggered_cycles),
                 static_cast<unsigned long long>(r.cycles - r.triggered_cycles));
  }
  std::fprintf(out,
               "control loop          %llu cycles, %llu overruns (%llu from the cycle's own work)\n"
               "wake-up latency       p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.1f us\n"
               "execution time        p50 %.0f us, p99 %.0f us, max %.1f us\n"
               "frame age at use      p50 %.0f us, p99 %.0f us, max %.1f us\n"
               "report to command     p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.1f us "
               "(a report decoded -> its command written)\n"
               "queue drops           sensor %llu, command %llu, telemetry %llu, dds %llu\n"
               "periods without frame %llu\n"
               "link                  %llu losses; frames ok %llu, crc errors %llu, cobs errors "
               "%llu, oversize %llu, sequence gaps %llu, reconnects %llu, board restarts %llu, "
               "dropped reports %llu, hello requests %llu, foreign frames %llu, malformed %llu\n"
               "late frames           %llu periods with the command ramped down; %llu commands "
               "expired on the board\n",
               static_cast<unsigned long long>(r.cycles),
               static_cast<unsigned long long>(r.overruns),
               static_cast<unsigned long long>(r.exec_overruns), r.wake_p50_us, r.wake_p99_us,
               r.wake_p999_us, r.wake_max_us, r.exec_p50_us, r.exec_p99_us, r.exec_max_us,
               r.frame_age_p50_us, r.frame_age_p99_us, r.frame_age_max_us,
               r.report_to_command_p50_us, r.report_to_command_p99_us, r.report_to_command_p999_us,
               r.report_to_command_max_us, static_cast<unsigned long long>(r.sensor_drops),
               static_cast<unsigned long long>(r.command_drops),
               static_cast<unsigned long long>(r.telemetry_drops),
               static_cast<unsigned long long>(r.dds_drops),
               static_cast<unsigned long long>(r.periods_without_frame),
               static_cast<unsigned long long>(r.link_faults),
               static_cast<unsigned long long>(r.link.frames_ok),
               static_cast<unsigned long long>(r.link.crc_errors),
               static_cast<unsigned long long>(r.link.cobs_errors),
               static_cast<unsigned long long>(r.link.oversize_frames),
               static_cast<unsigned long long>(r.link.sequence_gaps),
               static_cast<unsigned long long>(r.link.reconnects),
               static_cast<unsigned long long>(r.link.board_restarts),
               static_cast<unsigned long long>(r.link.dropped_reports),
               static_cast<unsigned long long>(r.link.hello_requests),
               static_cast<unsigned long long>(r.link.foreign_frames),
               static_cast<unsigned long long>(r.link.malformed),
               static_cast<unsigned long long>(r.ramped_periods),
               static_cast<unsigned long long>(r.link.commands_expired));
}

}  // namespace ddmr::runtime
