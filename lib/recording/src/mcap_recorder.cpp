#include "ddmr/recording/mcap_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "ddmr/telemetry/telemetry_messages.hpp"

namespace ddmr::recording {

McapRecorder::McapRecorder(const std::string& path, const RecorderConfig& config)
    : config_(config),
      file_(path, config.file),
      channels_(foxglove::robot_channels(config.robot_id)) {
  run_log_channel_ = file_.add_channel(RunLogChannel::spec(config.robot_id));
  for (const foxglove::ChannelSpec& c : channels_) {
    ids_[static_cast<std::size_t>(c.kind)] =
        file_.add_channel({c.topic, std::string(c.schema_name), std::string(c.schema_encoding),
                           std::string(c.schema), std::string(c.message_encoding)});
  }
  state_.robot_id(config.robot_id);
  stats_.robot_id(config.robot_id);
  event_.robot_id(config.robot_id);
  last_log_time_ns_ = config.start_ns;
  if (!config.path.empty()) {
    foxglove::encode_path(config.path, config.start_ns, buffer_);
    write(foxglove::ChannelKind::kPath, config.start_ns);
  }
}

void McapRecorder::write(foxglove::ChannelKind kind, std::uint64_t log_time_ns) {
  const auto k = static_cast<std::size_t>(kind);
  file_.write(ids_[k], log_time_ns, sequences_[k]++,
              std::string_view(reinterpret_cast<const char*>(buffer_.data()), buffer_.size()));
}

void McapRecorder::write_sample(const runtime::StateSample& s, double progress,
                                std::uint64_t log_time_ns) {
  last_log_time_ns_ = std::max(last_log_time_ns_, log_time_ns);
  run_log_.encode(s.record, row_buffer_);
  file_.write(run_log_channel_, last_log_time_ns_, rows_++, row_buffer_);
  telemetry::fill_robot_state(s, progress, last_log_time_ns_, state_);
  for (const foxglove::ChannelSpec& c : channels_) {
    if (c.source == foxglove::ChannelSource::kRobotState) {
      foxglove::encode_from_state(c.kind, state_, buffer_);
      write(c.kind, last_log_time_ns_);
    }
  }
}

void McapRecorder::record_step(const runlog::StepRecord& r) {
  runtime::StateSample s;  // tracking, link ok: what the simulator's step is
  s.cycle = rows_;
  s.record = r;
  const double total = config_.reference_duration_s;
  const double progress = total > 0.0 ? std::min(1.0, r.t_s / total) : 0.0;
  const double t_ns = std::max(0.0, std::round(r.t_s * 1e9));
  write_sample(s, progress, config_.start_ns + static_cast<std::uint64_t>(t_ns));
}

void McapRecorder::on_state(const runtime::StateSample& sample, double progress) {
  if (sample.final) {
    return;  // a copy of the last row, sent for the run's final state: not a CSV row
  }
  write_sample(sample, progress,
               config_.start_ns + sample.cycle * static_cast<std::uint64_t>(config_.period_ns));
}

void McapRecorder::on_loop_stats(const runtime::LoopReport& report) {
  telemetry::fill_loop_stats(report, last_log_time_ns_, report.dds_drops, report.dds_rejected,
                             stats_);
  for (const foxglove::ChannelSpec& c : channels_) {
    if (c.source == foxglove::ChannelSource::kLoopStats) {
      foxglove::encode_from_stats(c.kind, stats_, buffer_);
      write(c.kind, last_log_time_ns_);
    }
  }
}

void McapRecorder::write_event(runtime::EventKind kind, const std::string& text,
                               const runtime::CommandOutcome* answered) {
  telemetry::fill_event(kind, text, answered, last_log_time_ns_, ++events_, event_);
  foxglove::encode_event(event_, buffer_);
  write(foxglove::ChannelKind::kEvents, last_log_time_ns_);
}

void McapRecorder::on_event(runtime::EventKind kind, const std::string& text) {
  write_event(kind, text, nullptr);
}

void McapRecorder::on_command_outcome(const runtime::CommandOutcome& outcome,
                                      runtime::EventKind kind, const std::string& text) {
  write_event(kind, text, &outcome);
}

}  // namespace ddmr::recording
