#pragma once

#include <cstdint>
#include <cstdio>
#include <vector>

#include "ddmr/hal/link_counters.hpp"
#include "ddmr/hal/link_status.hpp"
#include "ddmr/runlog/run_metrics.hpp"

namespace ddmr::runtime {

/// The control loop's statistics: for the final summary, the status line and the DDS
/// loop-statistics topic.
struct LoopReport {
  std::uint64_t exec_overruns = 0;  ///< cycles whose own work took longer than a period
  std::uint64_t cycles = 0;
  bool sensor_cycle = false;           ///< run.cycle: sensor (else the timer released them)
  std::uint64_t triggered_cycles = 0;  ///< sensor: released by a report (the rest: watchdog)
  std::uint64_t overruns = 0;
  double wake_p50_us = 0, wake_p99_us = 0, wake_p999_us = 0, wake_max_us = 0;
  double exec_p50_us = 0, exec_p99_us = 0, exec_max_us = 0;
  /// A fresh frame's age at the cycle that took it (ControlCycleConfig::frame_age).
  double frame_age_p50_us = 0, frame_age_p99_us = 0, frame_age_max_us = 0;
  /// A report's receive to its command's write, in the I/O thread
  /// (IoWorkerConfig::report_to_command).
  double report_to_command_p50_us = 0, report_to_command_p99_us = 0, report_to_command_p999_us = 0,
         report_to_command_max_us = 0;
  /// The predictor's latency (controller.prediction) and the measured command latency, from
  /// a command's computation to the board taking it (command_latency.hpp): its p50, of
  /// command_latency_samples commands. `prediction_compared`: the prediction is on or auto.
  bool prediction_compared = false, prediction_auto = false;
  double prediction_latency_us = 0, command_latency_p50_us = 0;
  std::uint64_t command_latency_samples = 0;
  std::uint64_t sensor_drops = 0, command_drops = 0, telemetry_drops = 0, dds_drops = 0;
  /// Samples received from DDS and refused at the boundary (docs/security.md).
  std::uint64_t dds_rejected = 0;
  std::uint64_t periods_without_frame = 0;
  std::uint64_t link_faults = 0;  ///< link losses (the wheels were commanded to zero)
  hal::LinkCounters link;
  std::uint64_t ramped_periods = 0;  ///< commands scaled down because the frame was late
  hal::LinkStatus link_status;       ///< the newest snapshot from the I/O thread
};

void print_loop_report(std::FILE* out, const LoopReport& r);

/// The loop's and the link's counters for `ddmr run --summary-json`, keyed as the LoopStats
/// fields where one exists, else as the members here (docs/counters.md).
std::vector<runlog::SummaryCounter> loop_counters(const LoopReport& r);

}  // namespace ddmr::runtime
