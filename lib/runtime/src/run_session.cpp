#include "ddmr/runtime/run_session.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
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
#include "ddmr/runtime/prediction_latency.hpp"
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

/// The three threads' queues (docs/realtime.md), the link's status snapshots and the operator
/// answers, and the I/O thread's word that the board was refused. Built at start-up, never
/// resized.
struct Queues {
  explicit Queues(std::size_t telemetry_capacity) : telemetry(telemetry_capacity) {}
  rt::SpscQueue<SensorSample> sensor{256};
  rt::SpscQueue<hal::WheelCommand> command{256};
  rt::SpscQueue<StateSample> telemetry;
  rt::SpscQueue<hal::LinkStatus> status{64};
  std::atomic<bool> link_refused{false};
  rt::SpscQueue<CommandOutcome> outcome{64};
};

/// The histograms the summary reports beside the loop's own: the frame's age at the cycle
/// that takes it (the control thread's), a report to its command and the command latency
/// (the I/O thread's); and the predictor's latency against the measured one (the main
/// thread's, docs/control.md).
struct Latencies {
  explicit Latencies(const PredictionLatencyConfig& p) : prediction(p) {}
  rt::LatencyHistogram frame_age{100'000};          // 1 us buckets up to 100 ms
  rt::LatencyHistogram report_to_command{100'000};  // the I/O thread's, IoWorkerConfig
  CommandLatency command;                           // the I/O thread's, IoWorkerConfig
  PredictionLatency prediction;
};

/// The predictor's latency as configured (latency_s: auto, its guess) and the period, for
/// the comparison with the measured one.
PredictionLatencyConfig prediction_latency_config(const scenario::Scenario& s) {
  PredictionLatencyConfig c;
  c.automatic = s.prediction_latency_auto;
  c.configured_s = s.tracking.prediction.latency_s;
  c.period_s = 1.0 / s.control_rate_hz;
  c.compared = s.tracking.prediction.enabled() || s.prediction_latency_auto;
  return c;
}

/// The measured command latency into the comparison (the main thread's, every half second:
/// the median is O(buckets)); a line to say goes to `out`, prefixed with "ddmr run: ". At the
/// run's `end`, auto's latency is no longer taken (the summary says what was used); a fixed
/// one is still compared.
void update_prediction_latency(Latencies& lat, double trajectory_s, std::FILE* out,
                               bool end = false) {
  const rt::LatencyHistogram& h = lat.command.histogram();
  const double measured_s = h.percentile_us(0.5) * 1e-6;
  if (end && lat.prediction.automatic()) {
    lat.prediction.note(measured_s, h.count());
    return;
  }
  const std::string line = lat.prediction.update(trajectory_s, measured_s, h.count());
  if (!line.empty() && out != nullptr) {
    std::fprintf(out, "ddmr run: %s\n", line.c_str());
    std::fflush(out);
  }
}

/// The control period from control_rate_hz. Throws RunError for a rate above 1000 Hz and,
/// with run.cycle: sensor, for one that is not the board's report rate.
rt::PeriodicLoopConfig make_loop_config(const scenario::Scenario& scenario) {
  rt::PeriodicLoopConfig lc;
  if (!(scenario.control_rate_hz <= 1000.0)) {
    throw RunError("control_rate_hz " + std::to_string(scenario.control_rate_hz) +
                   " is above the 1000 Hz that ddmr run supports (" + scenario.source + ")");
  }
  lc.period_ns = static_cast<std::int64_t>(std::llround(1e9 / scenario.control_rate_hz));
  if (scenario.run.cycle == scenario::RunConfig::Cycle::kSensor) {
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
  return lc;
}

/// The control cycle's configuration: the run's thresholds and timeouts (run.*), the start
/// pose, and where it finds the queues and histograms it shares.
ControlCycleConfig make_cycle_config(const scenario::RunConfig& rc, const RunOptions& options,
                                     const kinematics::Pose2& start, Queues& queues,
                                     Latencies& latencies, double rest_s) {
  ControlCycleConfig cc;
  cc.rest_ns = static_cast<std::int64_t>(rest_s * 1e9);
  // The run's one set of link thresholds: the control cycle alone judges the link by them.
  cc.link = {static_cast<std::int64_t>(rc.link_degraded_s * 1e9),
             static_cast<std::int64_t>(rc.link_timeout_s * 1e9)};
  cc.start_timeout_ns = static_cast<std::int64_t>(rc.start_timeout_s * 1e9);
  cc.settle_s = rc.settle_s;
  cc.max_outage_ns = static_cast<std::int64_t>(rc.max_outage_s * 1e9);
  cc.initial_pose = start;
  cc.link_refused = &queues.link_refused;
  cc.frame_age = &latencies.frame_age;
  if (latencies.prediction.automatic()) {
    cc.prediction_latency_s = &latencies.prediction.used();
  }
  cc.operator_commands = options.operator_commands;
  cc.operator_outcomes = &queues.outcome;
  cc.operator_heartbeat_ns = static_cast<std::int64_t>(rc.operator_heartbeat_s * 1e9);
  cc.unsecured_commands = rc.unsecured_commands == scenario::RunConfig::UnsecuredCommands::kAll
                              ? UnsecuredCommands::kAll
                              : UnsecuredCommands::kStopOnly;
  return cc;
}

/// The loop's figures so far, for LoopStats samples (the telemetry thread, during the run)
/// and the summary (the main thread, after it). `link` may be null (not opened yet).
LoopReport loop_report(const rt::PeriodicLoop& loop, bool sensor_cycle, const Latencies& lat,
                       const Queues& queues, const TelemetrySink* sink, const ControlCycle& cycle,
                       const hal::RobotLink* link) {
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
  lr.frame_age_p50_us = lat.frame_age.percentile_us(0.5);
  lr.frame_age_p99_us = lat.frame_age.percentile_us(0.99);
  lr.frame_age_max_us = static_cast<double>(lat.frame_age.max_ns()) / 1e3;
  lr.report_to_command_p50_us = lat.report_to_command.percentile_us(0.5);
  lr.report_to_command_p99_us = lat.report_to_command.percentile_us(0.99);
  lr.report_to_command_p999_us = lat.report_to_command.percentile_us(0.999);
  lr.report_to_command_max_us = static_cast<double>(lat.report_to_command.max_ns()) / 1e3;
  lr.prediction_compared = lat.prediction.compared();
  lr.prediction_auto = lat.prediction.automatic();
  lr.prediction_latency_us = lat.prediction.used_s() * 1e6;
  lr.command_latency_p50_us = lat.prediction.measured_s() * 1e6;
  lr.command_latency_samples = lat.prediction.samples();
  lr.sensor_drops = queues.sensor.drops();
  lr.command_drops = queues.command.drops();
  lr.telemetry_drops = queues.telemetry.drops();
  lr.dds_drops = sink != nullptr ? sink->dropped() : 0;
  lr.dds_rejected = sink != nullptr ? sink->rejected() : 0;
  lr.periods_without_frame = cycle.periods_without_frame();
  lr.link_faults = cycle.link_faults();
  lr.ramped_periods = cycle.ramped_periods();
  if (link != nullptr) {
    lr.link = link->counters();
  }
  return lr;
}

/// The telemetry thread's configuration: the CSV, the status line, the DDS sink and where it
/// takes the loop's figures, the link's statuses and the operator answers from.
TelemetryWorkerConfig make_telemetry_config(const scenario::RunConfig& rc,
                                            const RunOptions& options,
                                            const trajectory::ReferenceTable& reference,
                                            std::function<LoopReport()> loop_stats, Queues& queues,
                                            const PredictionLatency* prediction) {
  TelemetryWorkerConfig tc;
  tc.csv_path = options.csv_path;
  tc.status_period_s = rc.status_period_s;
  tc.reference_duration_s = reference.duration_s();
  tc.reference_length_m = reference.length_m();
  tc.status_out = options.status_out;
  tc.sink = options.sink;
  tc.state_every_n = options.state_every_n;
  tc.recorder = options.recorder;
  tc.loop_stats = std::move(loop_stats);
  tc.link_status = &queues.status;
  tc.operator_outcomes = &queues.outcome;
  tc.prediction_latency = prediction;
  return tc;
}

/// The robot link (the options' factory, else the configured backend), opened. Throws
/// RunError when it cannot be opened.
std::unique_ptr<hal::RobotLink> open_link(const scenario::Scenario& scenario,
                                          const RunOptions& options,
                                          const kinematics::Pose2& start) {
  std::unique_ptr<hal::RobotLink> link = options.make_link != nullptr
                                             ? options.make_link({scenario, start})
                                             : make_link({scenario, start});
  std::string link_error;
  if (!link->open(link_error)) {
    throw RunError("cannot open the " + std::string(link->name()) + " link: " + link_error);
  }
  return link;
}

/// "a; b": the process set-up's warnings, then the last word's when it is not installed.
std::string setup_warning(const rt::ProcessSetup& process, bool last_word,
                          const std::string& last_word_error) {
  std::string warning;
  for (const auto& w : process.warnings()) {
    warning += (warning.empty() ? "" : "; ") + w;
  }
  if (!last_word) {
    warning += (warning.empty() ? "" : "; ") + last_word_error;
  }
  return warning;
}

/// The control thread: SCHED_FIFO at run.control_priority on run.control_cpu (when the CPU
/// exists) with options.realtime, else a normal thread.
rt::ThreadSpec control_thread_spec(const scenario::RunConfig& rc, const RunOptions& options) {
  rt::ThreadSpec spec;
  spec.name = "ddmr-control";
  spec.policy = options.realtime ? rt::SchedPolicy::kFifo : rt::SchedPolicy::kOther;
  spec.priority = options.realtime ? rc.control_priority : 0;
  spec.cpu =
      options.realtime && rc.control_cpu < static_cast<int>(std::thread::hardware_concurrency())
          ? rc.control_cpu
          : -1;
  return spec;
}

/// The I/O thread feeds the control thread: real-time too when permitted, below it. If
/// refused it runs at normal priority; the control thread's report already said why.
rt::ThreadSpec io_thread_spec(const scenario::RunConfig& rc, const RunOptions& options) {
  rt::ThreadSpec spec;
  spec.name = "ddmr-io";
  spec.policy = options.realtime ? rt::SchedPolicy::kFifo : rt::SchedPolicy::kOther;
  spec.priority = options.realtime ? std::max(1, rc.control_priority - 10) : 0;
  return spec;
}

/// The loop's histograms beside the log (`run.csv` -> `run.latency.csv`), for the report's
/// latency figure: one row a 1 us bucket up to the last one used, then the overflow. Nothing
/// is written when the file cannot be opened.
void write_latency_csv(const std::string& csv_path, const rt::PeriodicLoop& loop) {
  std::string path = csv_path;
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

/// The outcome's record of how the run ended, from the joined threads: the cycle's state,
/// the telemetry's summary, the loop's figures and the threads' failures.
void record_end(RunOutcome& outcome, const ControlCycle& cycle, const TelemetryWorker& telemetry,
                const scenario::ControlStack& stack, const hal::RobotLink& link,
                const scenario::Scenario& scenario, const LoopReport& loop,
                const ThreadFailure& io_failure, const ThreadFailure& telemetry_failure) {
  outcome.state = cycle.state();
  outcome.fault = cycle.fault();
  outcome.stopped_by_request = cycle.stopped_by_request();
  outcome.stopped_by_operator = cycle.stopped_by_operator();
  outcome.status_output_failed = telemetry.status_output_failed();
  outcome.summary = telemetry.summary();
  outcome.ground_truth = telemetry.had_truth();
  outcome.summary.controller = std::string(stack.controller().name());
  outcome.summary.plant = std::string(link.name());
  outcome.summary.rate_hz = scenario.control_rate_hz;
  outcome.loop = loop;
  outcome.estimate_lost_at_s = cycle.estimate_lost_at_s();
  outcome.loop.link_status = outcome.link_status;
  if (telemetry_failure.failed()) {
    outcome.telemetry_stopped = failure_line("telemetry", telemetry_failure);
  } else if (!telemetry.sink_error().empty()) {
    outcome.telemetry_stopped = telemetry.sink_error();  // the worker gave up its sink
  }
  outcome.recording_stopped = telemetry.recorder_error();
  if (io_failure.failed()) {
    outcome.io_failure = failure_line("the I/O thread", io_failure);
  }
}

/// What the threads run on: the parts run_session built, by reference (they outlive the
/// threads, which run_threads joins before it returns).
struct SessionParts {
  const scenario::RunConfig& rc;
  const RunOptions& options;
  bool require_rt;
  bool sensor_cycle;
  std::int64_t period_ns;
  std::int64_t watchdog_ns;
  Queues& queues;
  rt::WakeSignal& release;
  rt::PeriodicLoop& loop;
  ControlCycle& cycle;
  TelemetryWorker& telemetry;
  hal::RobotLink& link;
  IoWorker& io;
  Latencies& latencies;
};

/// The control thread's body: waits for `go`, then runs the loop (released by the timer, or
/// by the sensor reports with the watchdog) until the cycle ends it, then sets `done`.
/// Real-time safe from `go` on: the loop and the cycle are.
void run_control(const SessionParts& s, const std::atomic<bool>& go,
                 const std::atomic<bool>& loop_stop, std::atomic<bool>& done) {
  const rt::LastWord::ThreadStack signal_stack;  // a stack overflow still says its word
  while (!go.load(std::memory_order_acquire)) {
    std::this_thread::yield();
  }
  if (s.sensor_cycle) {
    s.loop.run_triggered(
        s.release, s.watchdog_ns, s.period_ns / 2,
        [&] { return s.queues.sensor.size_approx() > 0; }, s.cycle, loop_stop);
  } else {
    s.loop.run(s.cycle, loop_stop);
  }
  done.store(true, std::memory_order_release);
}

/// The I/O thread's body: the worker until `stop`. Lets no exception escape (std::terminate
/// would abort the process with the wheels at their last command): a failure is recorded in
/// `failure` at the trajectory's time, and then the link, in a state nobody knows, gets one
/// zero command if it takes it (the control thread's zeros have no way out any more); the
/// main thread stops the run.
void run_io(const SessionParts& s, const std::atomic<bool>& stop, ThreadFailure& failure) {
  const rt::LastWord::ThreadStack signal_stack;
  const auto trajectory_s = [&s] { return s.cycle.trajectory_time_s(); };
  if (!failure.guard([&] { s.io.run(stop); }, trajectory_s)) {
    (void)failure.guard(
        [&] {
          hal::WheelCommand zero;
          (void)s.link.write_command(zero);
        },
        trajectory_s);
  }
}

/// The telemetry thread's body: the worker until the control thread is `done`. A failure
/// (recorded in `failure`, at the trajectory's time, never escaping) just ends it: the control
/// loop goes on, its samples, link statuses and operator answers counted as queue drops,
/// never waited for.
void run_telemetry(const SessionParts& s, const std::atomic<bool>& done, ThreadFailure& failure) {
  const rt::LastWord::ThreadStack signal_stack;
  (void)failure.guard([&] { s.telemetry.run(done); }, [&s] { return s.cycle.trajectory_time_s(); });
}

/// The start-up's warnings, the control thread's first: into the outcome, and to `on_warning`
/// when there is one.
void report_warning(const rt::ThreadStartReport& control, std::string warning,
                    void (*on_warning)(const std::string&), RunOutcome& outcome) {
  outcome.realtime = control.realtime;
  if (!control.warning.empty()) {
    warning = control.warning + (warning.empty() ? "" : "; " + warning);
  }
  outcome.rt_warning = warning;
  if (!warning.empty() && on_warning != nullptr) {
    on_warning(warning);
  }
}

/// The main thread until the control thread is `done`: a stop signal, a failed status
/// output or a gone I/O thread requests the cycle's stop (polled every 5 ms).
void watch_for_stop(const SessionParts& s, const ThreadFailure& io_failure,
                    const std::atomic<bool>& done) {
  std::int64_t next_latency_ns = rt::monotonic_ns();
  while (!done.load(std::memory_order_acquire)) {
    if (rt::monotonic_ns() >= next_latency_ns) {
      update_prediction_latency(s.latencies, s.cycle.trajectory_time_s(), s.options.notice_out);
      next_latency_ns = rt::monotonic_ns() + 500'000'000;
    }
    if ((s.options.stop_signal != nullptr &&
         s.options.stop_signal->load(std::memory_order_relaxed)) ||
        s.telemetry.status_output_failed() || io_failure.failed()) {
      s.cycle.request_stop();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

/// The threads: the control thread (its real-time report and the start-up's `warning` into
/// the outcome and to `on_warning`), then the I/O and the telemetry threads, all released
/// together; the main thread watches for a stop until the control thread is done, then joins
/// them in order (the I/O thread last sends the final zero). Throws rt::RtError when the
/// control thread's real-time set-up is required and refused.
void run_threads(const SessionParts& s, std::string warning, void (*on_warning)(const std::string&),
                 RunOutcome& outcome, ThreadFailure& io_failure, ThreadFailure& telemetry_failure) {
  std::atomic<bool> control_done{false};
  std::atomic<bool> io_stop{false};
  std::atomic<bool> loop_stop{false};
  std::atomic<bool> go{false};
  rt::RtThread control_thread(
      control_thread_spec(s.rc, s.options), [&] { run_control(s, go, loop_stop, control_done); },
      s.require_rt);
  report_warning(control_thread.report(), std::move(warning), on_warning, outcome);
  rt::RtThread io_thread(
      io_thread_spec(s.rc, s.options), [&] { run_io(s, io_stop, io_failure); }, false);
  rt::ThreadSpec telemetry_spec;
  telemetry_spec.name = "ddmr-telemetry";
  rt::RtThread telemetry_thread(
      telemetry_spec, [&] { run_telemetry(s, control_done, telemetry_failure); }, false);
  go.store(true, std::memory_order_release);

  watch_for_stop(s, io_failure, control_done);
  control_thread.join();
  // The I/O thread sends what is still queued (the control thread's final zero) and a
  // zero of its own before it returns.
  io_stop.store(true, std::memory_order_release);
  io_thread.join();
  telemetry_thread.join();
}

/// The I/O worker's release of a sensor cycle: a report later than this releases the cycle
/// anyway (the watchdog), so that the link's health is judged and the command ramped down as
/// the timer cycle would. Releases are at least half a period apart: the reports buffered
/// while the host was held up come out of the port together, and one cycle each, a few
/// microseconds apart, would feed the controller a burst of stale frames at dt ~ 0 (a
/// derivative kick per frame, seen with SIGSTOP; docs/benchmarks.md, section 5, measures the
/// hold-up case with this rule).
std::int64_t watchdog_ns_of(std::int64_t period_ns) {
  return period_ns * kWatchdogHalfPeriods / 2;
}

/// After the threads: the link's last status (then it is closed), the outcome's record of the
/// end, and the latency CSV beside the run's CSV. Throws RunError when the run's CSV could
/// not be written.
void finish_run(RunOutcome& outcome, hal::RobotLink& link, const ControlCycle& cycle,
                const TelemetryWorker& telemetry, const scenario::ControlStack& stack,
                const scenario::Scenario& scenario, const LoopReport& loop_report,
                const rt::PeriodicLoop& loop, const RunOptions& options,
                const ThreadFailure& io_failure, const ThreadFailure& telemetry_failure) {
  record_end(outcome, cycle, telemetry, stack, link, scenario, loop_report, io_failure,
             telemetry_failure);
  if (!options.csv_path.empty()) {
    write_latency_csv(options.csv_path, loop);
  }
  if (!telemetry.csv_ok()) {
    throw RunError("error writing " + options.csv_path);
  }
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
  const trajectory::ReferenceSample first = reference.sample(0.0);
  const kinematics::Pose2 start{first.x_m, first.y_m, first.theta_rad};

  // The queues and the control cycle.
  Queues queues(rc.telemetry_queue);
  Latencies latencies(prediction_latency_config(scenario));
  const rt::PeriodicLoopConfig lc = make_loop_config(scenario);
  const bool sensor_cycle = rc.cycle == scenario::RunConfig::Cycle::kSensor;
  ControlCycle cycle(
      stack.tracking(), queues.sensor, queues.command, queues.telemetry,
      make_cycle_config(rc, options, start, queues, latencies, scenario.estimator.rest_s));
  rt::PeriodicLoop loop(lc);

  // The telemetry worker. Whatever happens to the DDS side or the port, the last word is
  // ready before anything moves: a fatal signal (a crash in any thread, an abort) writes the
  // serial link's zero command to the port before the process dies of it
  // (rt/include/ddmr/rt/last_word.hpp).
  std::unique_ptr<hal::RobotLink> link_holder;
  std::string last_word_error;
  const bool last_word = rt::LastWord::install(last_word_error);
  auto report = [&]() {
    return loop_report(loop, sensor_cycle, latencies, queues, options.sink, cycle,
                       link_holder.get());
  };
  TelemetryWorker telemetry(
      queues.telemetry, loop, curve,
      make_telemetry_config(rc, options, reference, report, queues, &latencies.prediction));

  // The link and the I/O worker.
  link_holder = open_link(scenario, options, start);
  hal::RobotLink* link = link_holder.get();
  rt::WakeSignal release;
  IoWorkerConfig ic;
  ic.release = sensor_cycle ? &release : nullptr;
  ic.report_to_command = &latencies.report_to_command;
  ic.command_latency = &latencies.command;
  IoWorker io(*link, queues.sensor, queues.command, &queues.status, &queues.link_refused, ic);

  // Memory is locked before the threads start, so that their stacks are locked too.
  rt::ProcessSetup process(
      {rc.lock_memory && options.realtime, rc.hold_cpu_dma_latency && options.realtime});
  RunOutcome outcome;
  outcome.memory_locked = process.memory_locked();
  std::string warning = setup_warning(process, last_word, last_word_error);
  if (require_rt && rc.lock_memory && !process.memory_locked()) {
    throw RunError("real-time set-up required (--require-rt) but refused: " + warning);
  }

  // --- the threads ---
  ThreadFailure io_failure;
  ThreadFailure telemetry_failure;
  run_threads({rc, options, require_rt, sensor_cycle, lc.period_ns, watchdog_ns_of(lc.period_ns),
               queues, release, loop, cycle, telemetry, *link, io, latencies},
              std::move(warning), on_warning, outcome, io_failure, telemetry_failure);

  // The outcome.
  update_prediction_latency(latencies, cycle.trajectory_time_s(), options.notice_out, true);
  outcome.link_status = link->status(rt::monotonic_ns());
  link->close();
  finish_run(outcome, *link, cycle, telemetry, stack, scenario, report(), loop, options, io_failure,
             telemetry_failure);
  return outcome;
}

namespace {

/// "prediction latency    used 10.0 ms (auto), measured 9.6 ms (median of N commands, ...)".
std::string prediction_latency_line(const LoopReport& r) {
  char line[256];
  char used[64] = "off";
  if (r.prediction_compared) {
    std::snprintf(used, sizeof used, "used %.1f ms%s", r.prediction_latency_us * 1e-3,
                  r.prediction_auto ? " (auto)" : "");
  }
  std::snprintf(line, sizeof line,
                "prediction latency    %s, measured %.1f ms (median of %llu commands, a command "
                "computed -> taken by the board)\n",
                used, r.command_latency_p50_us * 1e-3,
                static_cast<unsigned long long>(r.command_latency_samples));
  return line;
}

}  // namespace

void print_loop_report(std::FILE* out, const LoopReport& r) {
  if (r.sensor_cycle) {
    std::fprintf(out,
                 "cycle                 sensor: %llu released by a report, %llu by the watchdog\n",
                 static_cast<unsigned long long>(r.triggered_cycles),
                 static_cast<unsigned long long>(r.cycles - r.triggered_cycles));
  }
  std::fprintf(
      out,
      "control loop          %llu cycles, %llu overruns (%llu from the cycle's own work)\n"
      "wake-up latency       p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.1f us\n"
      "execution time        p50 %.0f us, p99 %.0f us, max %.1f us\n"
      "frame age at use      p50 %.0f us, p99 %.0f us, max %.1f us\n"
      "report to command     p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.1f us "
      "(a report decoded -> its command written)\n"
      "%s"
      "queue drops           sensor %llu, command %llu, telemetry %llu, dds %llu; "
      "%llu received samples rejected\n"
      "periods without frame %llu\n"
      "link                  %llu losses; frames ok %llu, crc errors %llu, cobs errors "
      "%llu, oversize %llu, sequence gaps %llu, reconnects %llu, board restarts %llu, "
      "dropped reports %llu, hello requests %llu, foreign frames %llu, malformed %llu, bad "
      "length %llu, commands sent %llu\n"
      "late frames           %llu periods with the command ramped down; %llu commands "
      "expired on the board; %llu commands zeroed at the write (past their report's "
      "validity)\n"
      "board checks          %llu implausible count changes; %llu report rate warnings\n",
      static_cast<unsigned long long>(r.cycles), static_cast<unsigned long long>(r.overruns),
      static_cast<unsigned long long>(r.exec_overruns), r.wake_p50_us, r.wake_p99_us,
      r.wake_p999_us, r.wake_max_us, r.exec_p50_us, r.exec_p99_us, r.exec_max_us,
      r.frame_age_p50_us, r.frame_age_p99_us, r.frame_age_max_us, r.report_to_command_p50_us,
      r.report_to_command_p99_us, r.report_to_command_p999_us, r.report_to_command_max_us,
      prediction_latency_line(r).c_str(), static_cast<unsigned long long>(r.sensor_drops),
      static_cast<unsigned long long>(r.command_drops),
      static_cast<unsigned long long>(r.telemetry_drops),
      static_cast<unsigned long long>(r.dds_drops), static_cast<unsigned long long>(r.dds_rejected),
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
      static_cast<unsigned long long>(r.link.bad_length),
      static_cast<unsigned long long>(r.link.commands_sent),
      static_cast<unsigned long long>(r.ramped_periods),
      static_cast<unsigned long long>(r.link.commands_expired),
      static_cast<unsigned long long>(r.link.stale_commands_zeroed),
      static_cast<unsigned long long>(r.link.implausible_counts),
      static_cast<unsigned long long>(r.link.report_rate_warnings));
}

std::vector<runlog::SummaryCounter> loop_counters(const LoopReport& r) {
  const hal::LinkCounters& l = r.link;
  const auto used_us = static_cast<std::uint64_t>(std::llround(r.prediction_latency_us));
  const auto measured_us = static_cast<std::uint64_t>(std::llround(r.command_latency_p50_us));
  return {{"cycles", r.cycles},
          {"triggered_cycles", r.triggered_cycles},
          {"overruns", r.overruns},
          {"exec_overruns", r.exec_overruns},
          {"sensor_drops", r.sensor_drops},
          {"command_drops", r.command_drops},
          {"telemetry_drops", r.telemetry_drops},
          {"dds_drops", r.dds_drops},
          {"rejected_samples", r.dds_rejected},
          {"periods_without_frame", r.periods_without_frame},
          {"link_faults", r.link_faults},
          {"frames_ok", l.frames_ok},
          {"crc_errors", l.crc_errors},
          {"cobs_errors", l.cobs_errors},
          {"oversize_frames", l.oversize_frames},
          {"sequence_gaps", l.sequence_gaps},
          {"reconnects", l.reconnects},
          {"board_restarts", l.board_restarts},
          {"dropped_reports", l.dropped_reports},
          {"hello_requests", l.hello_requests},
          {"foreign_frames", l.foreign_frames},
          {"malformed", l.malformed},
          {"bad_length", l.bad_length},
          {"commands_sent", l.commands_sent},
          {"ramped_periods", r.ramped_periods},
          {"commands_expired", l.commands_expired},
          {"stale_commands_zeroed", l.stale_commands_zeroed},
          {"implausible_counts", l.implausible_counts},
          {"report_rate_warnings", l.report_rate_warnings},
          {"command_latency_samples", r.command_latency_samples},
          {"prediction_latency_us", used_us},
          {"command_latency_median_us", measured_us}};
}

}  // namespace ddmr::runtime
