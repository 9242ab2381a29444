#pragma once

// `ddmr run`: builds everything at start-up, then runs three threads connected only by
// SPSC queues: control (SCHED_FIFO, pinned), sensor / I/O (owns the HAL) and telemetry.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ddmr/runlog/run_metrics.hpp"
#include "ddmr/runtime/control_cycle.hpp"
#include "ddmr/runtime/hal_backends.hpp"
#include "ddmr/runtime/loop_report.hpp"
#include "ddmr/runtime/operator_command.hpp"
#include "ddmr/runtime/telemetry_sink.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::runtime {

struct RunOptions {
  std::string csv_path;
  bool require_rt = false;  ///< or-ed with the config's run.require_rt
  /// false (`ddmr run --no-rt`): no SCHED_FIFO, no pinning, no mlockall, asked for nothing
  /// and so warned of nothing; for many simulated robots sharing one host (scripts/fleet-sim).
  bool realtime = true;
  std::FILE* status_out = stdout;
  /// Where the prediction's latency is reported during the run: a configured latency more
  /// than a period off the measured one (a warning, once), auto's taking of it (null: not).
  std::FILE* notice_out = stderr;
  /// Set from a signal handler to ask for a safe stop (may be null).
  const std::atomic<bool>* stop_signal = nullptr;
  /// Telemetry besides the CSV (DDS); owned by the caller. The state goes out every
  /// `state_every_n`-th period.
  TelemetrySink* sink = nullptr;
  int state_every_n = 1;
  /// The recording (`ddmr run --mcap`), owned by the caller: every state sample, event and
  /// statistics, on the telemetry thread. Null: none.
  TelemetrySink* recorder = nullptr;
  /// Operator commands (`ddmr ctl`) from the DDS side, popped by the control thread; null:
  /// none. Owned by the caller.
  rt::SpscQueue<OperatorCommand>* operator_commands = nullptr;
  /// Tests: builds the link instead of the hal.backend registry (null: the registry's).
  std::unique_ptr<hal::RobotLink> (*make_link)(const LinkSettings& settings) = nullptr;
};

struct RunOutcome {
  RunState state = RunState::kWaitingForSensor;
  Fault fault = Fault::kNone;
  bool stopped_by_request = false;
  bool stopped_by_operator = false;  ///< by `ddmr ctl stop` (stopped_by_request is set too)
  bool realtime = false;             ///< the control thread ran under SCHED_FIFO
  bool memory_locked = false;
  bool ground_truth = false;  ///< errors are against the simulator's truth, else the estimate
  std::string rt_warning;     ///< one line, empty when everything was granted
  runlog::RunSummary summary;
  LoopReport loop;
  /// Trajectory time at which the estimate was lost (Fault::kEstimateLost), else negative.
  double estimate_lost_at_s = -1.0;
  hal::LinkStatus link_status;        ///< the link's last status (why it was held or refused)
  bool status_output_failed = false;  ///< the status stream closed: the run was stopped
  /// "telemetry stopped at t = 3.20 s: <what>" when an exception ended the telemetry thread:
  /// the run went on without it (no more CSV rows, status lines or DDS samples; the summary
  /// covers the samples before). Empty otherwise.
  std::string telemetry_stopped;
  /// "recording stopped at t = 3.20 s: <what>" when the recorder threw (a full disk): the
  /// run went on without it. Empty otherwise.
  std::string recording_stopped;
  /// "the I/O thread stopped at t = 3.20 s: <what>" when an exception ended the I/O thread:
  /// the link was lost, one zero command was tried on it and the run stopped (a fault:
  /// `ddmr run` exits 1). Empty otherwise.
  std::string io_failure;
};

/// Thrown for a start-up failure (the link cannot open, --require-rt refused, ...).
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

/// Runs the scenario in real time and returns when it completed, faulted or was stopped.
/// When the OS refuses real-time scheduling or memory locking, `on_warning` is called once,
/// before the run starts, with one line saying what was refused (unless require_rt, which
/// throws RunError or rt::RtError instead). Throws RunError on a start-up failure.
[[nodiscard]] RunOutcome run_session(const scenario::Scenario& scenario, const RunOptions& options,
                                     void (*on_warning)(const std::string&));

}  // namespace ddmr::runtime
