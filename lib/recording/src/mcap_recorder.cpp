#include "ddmr/recording/mcap_recorder.hpp"

#include <cmath>

namespace ddmr::recording {

McapRecorder::McapRecorder(const std::string& path, const RecorderConfig& config)
    : config_(config), file_(path, config.file) {
  run_log_channel_ = file_.add_channel(RunLogChannel::spec(config.robot_id));
}

void McapRecorder::write_row(const runlog::StepRecord& r, std::uint64_t log_time_ns) {
  last_log_time_ns_ = std::max(last_log_time_ns_, log_time_ns);
  run_log_.encode(r, buffer_);
  file_.write(run_log_channel_, last_log_time_ns_, rows_++, buffer_);
}

void McapRecorder::record_step(const runlog::StepRecord& r) {
  const double t_ns = std::max(0.0, std::round(r.t_s * 1e9));
  write_row(r, config_.start_ns + static_cast<std::uint64_t>(t_ns));
}

void McapRecorder::on_state(const runtime::StateSample& sample, double /*progress*/) {
  if (sample.final) {
    return;  // a copy of the last row, sent for the run's final state: not a CSV row
  }
  write_row(sample.record,
            config_.start_ns + sample.cycle * static_cast<std::uint64_t>(config_.period_ns));
}

void McapRecorder::on_loop_stats(const runtime::LoopReport& /*report*/) {}

void McapRecorder::on_event(runtime::EventKind /*kind*/, const std::string& /*text*/) {}

}  // namespace ddmr::recording
