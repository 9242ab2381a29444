#pragma once

// The command latency `ddmr run` measures, the one controller.prediction.latency_s stands for:
// from a command's computation (WheelCommand::host_send_ns, the wake-up of the control cycle
// that computed it from a pose carried forward to that instant) to the board taking it. The
// board says which command it has taken in each report (SensorFrame::last_command_sequence),
// sampled at board_sample_host_ns (its clock mapped to the host's, hal::BoardClockMap). A
// command a report names for the first time was taken after the previous report was sampled
// and after it was written, and no later than this report was sampled: the measurement is the
// middle of that interval minus its computation, within half a report period (or half the
// interval from its write) of the truth. What it leaves out is what the board does after it
// takes a command: the production firmware's wheel PI runs every 5 ms (docs/control.md).
//
// Fed by the I/O thread only (it writes the commands and reads the reports); any thread may
// read the histogram. Real-time safe after construction (a fixed ring, one histogram bucket).

#include <array>
#include <cstddef>
#include <cstdint>

#include "ddmr/hal/sensor_frame.hpp"
#include "ddmr/hal/wheel_command.hpp"
#include "ddmr/rt/latency_histogram.hpp"

namespace ddmr::runtime {

class CommandLatency {
 public:
  /// Commands kept while their report is awaited: 64 at 1 kHz is 64 ms.
  static constexpr std::size_t kKept = 64;
  /// 1 us buckets up to 0.5 s, latency_s's bound (longer ones are the overflow). Allocates.
  CommandLatency() : histogram_(500'000) {}

  /// `command` went out at `written_ns` (sequence 0, a command of nobody's: not kept).
  void on_written(const hal::WheelCommand& command, std::int64_t written_ns) noexcept;
  /// A report from the board: records one latency when it names a command for the first time.
  void on_report(const hal::SensorFrame& frame) noexcept;

  [[nodiscard]] const rt::LatencyHistogram& histogram() const noexcept { return histogram_; }

 private:
  struct Sent {
    std::uint32_t sequence = 0;
    std::int64_t computed_ns = 0;
    std::int64_t written_ns = 0;
  };
  [[nodiscard]] const Sent* find(std::uint32_t sequence) const noexcept;

  std::array<Sent, kKept> sent_{};
  std::size_t next_ = 0;
  std::uint32_t last_taken_ = 0;         ///< the sequence the previous report named
  std::int64_t previous_sample_ns_ = 0;  ///< when the previous report was sampled (0: none)
  rt::LatencyHistogram histogram_;
};

}  // namespace ddmr::runtime
