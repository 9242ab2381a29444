#pragma once

// The telemetry thread (normal priority): drains the control thread's state samples,
// writes the CSV log (the columns of `ddmr sim`), keeps the run metrics, and prints a live
// status line about once a second.

#include <atomic>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include "ddmr/hal/link_status.hpp"
#include "ddmr/rt/periodic_loop.hpp"
#include "ddmr/rt/spsc_queue.hpp"
#include "ddmr/runlog/run_metrics.hpp"
#include "ddmr/runtime/operator_command.hpp"
#include "ddmr/runtime/prediction_latency.hpp"
#include "ddmr/runtime/state_sample.hpp"
#include "ddmr/runtime/telemetry_sink.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::runtime {

struct TelemetryWorkerConfig {
  std::string csv_path;          ///< empty: no log
  double status_period_s = 1.0;  ///< <= 0: no status line
  double reference_duration_s = 0.0;
  double reference_length_m = 0.0;
  std::FILE* status_out = stdout;
  TelemetrySink* sink = nullptr;  ///< e.g. DDS; null: none
  int state_every_n = 1;          ///< send every n-th state sample to the sink
  /// The recording (`ddmr run --mcap`; null: none): a second sink that is sent every state
  /// sample (the CSV's rows, not decimated), every event and the statistics.
  TelemetrySink* recorder = nullptr;
  std::function<LoopReport()> loop_stats;  ///< for the 1 Hz statistics
  /// The I/O thread's link snapshots (null: none): shown in the status line, sent with the
  /// loop statistics, and each new board event or link error becomes an event.
  rt::SpscQueue<hal::LinkStatus>* link_status = nullptr;
  /// The control thread's answers to operator commands (null: none): each one becomes an
  /// event (the acknowledgement) and a line on stderr.
  rt::SpscQueue<CommandOutcome>* operator_outcomes = nullptr;
  /// The predictor's latency and the measured one, for the status line (null: not shown).
  const PredictionLatency* prediction_latency = nullptr;
};

class TelemetryWorker {
 public:
  /// Opens the CSV (throws std::runtime_error when it cannot). Not real-time safe.
  TelemetryWorker(rt::SpscQueue<StateSample>& samples, const rt::PeriodicLoop& loop,
                  const trajectory::NurbsCurve& curve, const TelemetryWorkerConfig& config);

  /// Runs until `control_done` is set and the queue is empty.
  void run(const std::atomic<bool>& control_done);

  [[nodiscard]] runlog::RunSummary summary() const { return metrics_.summary(); }
  [[nodiscard]] std::uint64_t samples() const noexcept { return samples_; }
  /// Whether the samples carried the simulator's ground truth (else errors are against the
  /// estimate).
  [[nodiscard]] bool had_truth() const noexcept { return had_truth_; }
  [[nodiscard]] bool csv_ok() const noexcept { return !csv_.is_open() || csv_.good(); }
  /// The status stream failed (stdout closed: EPIPE with SIGPIPE ignored). The run is then
  /// stopped safely by its owner; nothing more is printed to it. Any thread.
  [[nodiscard]] bool status_output_failed() const noexcept {
    return status_failed_.load(std::memory_order_relaxed);
  }
  /// Why the sink (DDS) was given up during the run: it threw, and the run went on with
  /// the CSV, the metrics and the status line only. Empty while it works. After run().
  [[nodiscard]] const std::string& sink_error() const noexcept { return sink_error_; }
  /// The same for the recorder ("recording stopped at t = ...: <why>"). After run().
  [[nodiscard]] const std::string& recorder_error() const noexcept { return recorder_error_; }

 private:
  void consume(const StateSample& s);
  void derive_events(const StateSample& s);
  void derive_estimate_event(const StateSample& s);
  void print_status(bool final_line);
  /// "  latency 10.0 ms auto (measured 9.6)" for the status line, or empty.
  [[nodiscard]] std::string latency_text() const;
  void take_link_status(const hal::LinkStatus& s);
  void take_outcome(const CommandOutcome& o);
  /// Calls `send(sink)` on the sink and the recorder unless given up; an exception gives
  /// that one up for the rest of the run (said on stderr once, and by sink_error() or
  /// recorder_error()): telemetry never ends a run.
  template <typename Send>
  void to_sink(Send&& send) noexcept;
  template <typename Send>
  void to_one(TelemetrySink*& which, std::string& error, const char* what, Send&& send) noexcept;
  /// "awaiting HELLO: <last error>)" for the status line.
  const char* link_state_text();

  rt::SpscQueue<StateSample>& queue_;
  const rt::PeriodicLoop& loop_;
  TelemetryWorkerConfig config_;
  TelemetrySink* sink_;      ///< config_.sink until it throws, then null
  TelemetrySink* recorder_;  ///< config_.recorder until it throws, then null
  std::string sink_error_;
  std::string recorder_error_;
  runlog::RunMetrics metrics_;
  std::ofstream csv_;
  std::uint64_t samples_ = 0;
  StateSample last_{};
  bool status_is_tty_ = false;
  bool had_truth_ = false;
  bool started_ = false;
  std::uint8_t last_run_state_ = 1;
  std::uint8_t last_estimate_level_ = 0;
  std::uint8_t last_estimate_reason_ = 0;
  std::uint64_t state_counter_ = 0;
  hal::LinkStatus link_{};
  char link_text_[2 * hal::LinkStatus::kTextBytes] = {};
  bool have_link_ = false;
  std::atomic<bool> status_failed_{false};
};

}  // namespace ddmr::runtime
