#pragma once

// A run's MCAP recording (`ddmr sim --mcap`, `ddmr run --mcap`): the run log and the robot's
// Foxglove channels (lib/foxglove: the same channels and bytes `ddmr monitor --foxglove`
// serves), written by the telemetry thread of `ddmr run` (a runtime::TelemetrySink it sends
// every state sample, event and statistics) or by `ddmr sim`'s loop. Never on the control
// thread: the control thread's only part is the state sample it already pushes into its
// bounded SPSC queue, which drops and counts when the telemetry thread falls behind.
//
// Every state sample is one message on the run log and on each channel made from a state
// (state, odom, reference_pose, tf, wheels): as many as the CSV has rows. Log times: `ddmr
// run` stamps a state sample with the wall clock (CLOCK_REALTIME) of the run's start plus its
// cycle's number of periods, and an event or statistics with the last state's time; `ddmr
// sim` with its simulated time from 0 (deterministic: a simulation has no wall clock). The
// messages' own stamps (stamp_ns, the ROS 2 headers) are their log times.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ddmr/foxglove/channel_encoder.hpp"
#include "ddmr/foxglove/channel_spec.hpp"
#include "ddmr/recording/mcap_file.hpp"
#include "ddmr/recording/run_log_channel.hpp"
#include "ddmr/runtime/telemetry_sink.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::recording {

struct RecorderConfig {
  std::string robot_id = "ddmr";
  std::int64_t period_ns = 10'000'000;   ///< the control period
  std::uint64_t start_ns = 0;            ///< the log time of cycle 0 (or of t = 0 in sim)
  double reference_duration_s = 0.0;     ///< for a sim sample's progress (0: none)
  std::vector<foxglove::PathPose> path;  ///< the desired path, recorded once at the start
  McapFileOptions file;
};

class McapRecorder final : public runtime::TelemetrySink {
 public:
  /// Creates the file, declares the channels and records the path. Throws RecordingError.
  McapRecorder(const std::string& path, const RecorderConfig& config);

  /// `ddmr sim`: one control step (one CSV row), at its simulated time.
  void record_step(const runlog::StepRecord& r);

  // runtime::TelemetrySink, `ddmr run`'s telemetry thread. Each throws RecordingError on a
  // write error, and the worker then gives the recording up (the run goes on).
  void on_state(const runtime::StateSample& sample, double progress) override;
  void on_loop_stats(const runtime::LoopReport& report) override;
  void on_event(runtime::EventKind kind, const std::string& text) override;
  void on_command_outcome(const runtime::CommandOutcome& outcome, runtime::EventKind kind,
                          const std::string& text) override;
  [[nodiscard]] std::uint64_t dropped() const noexcept override { return 0; }

  /// Ends the file (the last chunk, the index, the footer). Throws RecordingError.
  void close() { file_.close(); }
  [[nodiscard]] const McapFile& file() const noexcept { return file_; }
  /// The run log's messages so far: the CSV's rows.
  [[nodiscard]] std::uint32_t rows() const noexcept { return rows_; }

 private:
  void write_sample(const runtime::StateSample& s, double progress, std::uint64_t log_time_ns);
  void write_event(runtime::EventKind kind, const std::string& text,
                   const runtime::CommandOutcome* answered);
  void write(foxglove::ChannelKind kind, std::uint64_t log_time_ns);

  RecorderConfig config_;
  McapFile file_;
  RunLogChannel run_log_;
  std::uint16_t run_log_channel_ = 0;
  std::vector<foxglove::ChannelSpec> channels_;
  std::array<std::uint16_t, foxglove::kChannelKinds> ids_{};
  std::array<std::uint32_t, foxglove::kChannelKinds> sequences_{};
  std::uint32_t rows_ = 0;
  std::uint32_t events_ = 0;
  std::uint64_t last_log_time_ns_ = 0;
  std::string row_buffer_;
  foxglove::CdrBuffer buffer_;
  telemetry::RobotState state_;
  telemetry::LoopStats stats_;
  telemetry::Event event_;
};

}  // namespace ddmr::recording
