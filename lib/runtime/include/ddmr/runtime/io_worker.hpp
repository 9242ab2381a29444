#pragma once

// The sensor / I/O thread: it owns the HAL. It reads sensor frames and pushes each to the
// control thread with its ground truth beside it (when the backend has one), sends the
// commands the control thread pushes back, and publishes the link's status (connection,
// counters, the board's identity, why it is held) to the telemetry thread. It does not judge
// the link's health: the control thread does, from the frames' receive times. Real-time priority
// below the control thread when permitted; it may block in the link's read (with a short timeout).
//
// With a release signal (run.cycle: sensor) each report pushed is followed by a notify that
// wakes the control thread, and the I/O thread then waits for the command computed from it
// and sends it at once: the control thread makes no system call to hand it back.

#include <atomic>
#include <cstdint>

#include "ddmr/hal/robot_link.hpp"
#include "ddmr/rt/latency_histogram.hpp"
#include "ddmr/rt/spsc_queue.hpp"
#include "ddmr/rt/wake_signal.hpp"
#include "ddmr/runtime/command_latency.hpp"
#include "ddmr/runtime/sensor_sample.hpp"

namespace ddmr::runtime {

struct IoWorkerConfig {
  /// A status snapshot goes out at least this often, and at once when the link's state,
  /// error or event changes.
  std::int64_t status_period_ns = 100'000'000;
  /// The sensor-released cycle: notified after every report pushed (null: the timer cycle).
  rt::WakeSignal* release = nullptr;
  /// With `release`: how long the I/O thread waits, spinning, for the command computed from
  /// the report it just handed over, before it goes back to reading. The control thread's
  /// wake-up plus its cycle take tens of microseconds; a command later than this is sent after
  /// the next read returns (within read_timeout_ns), as the timer cycle's are.
  std::int64_t command_wait_ns = 500'000;
  /// The longest the I/O thread blocks in the link's read: a command the control thread
  /// pushes meanwhile waits at most this long.
  std::int64_t read_timeout_ns = 500'000;
  /// When set, for each report the first command computed from it that is written: the
  /// write's end minus the report's receive time (the host's whole part of report -> command:
  /// the wait for the control cycle, the cycle, the way back). Written by the I/O thread only.
  rt::LatencyHistogram* report_to_command = nullptr;
  /// When set, the command latency's measurement: fed every command written and every
  /// report read (command_latency.hpp). I/O thread only.
  CommandLatency* command_latency = nullptr;
};

class IoWorker {
 public:
  /// `status` and `refused` may be null (no status published; refusals not signalled).
  IoWorker(hal::RobotLink& link, rt::SpscQueue<SensorSample>& sensors,
           rt::SpscQueue<hal::WheelCommand>& commands,
           rt::SpscQueue<hal::LinkStatus>* status = nullptr, std::atomic<bool>* refused = nullptr,
           const IoWorkerConfig& config = {}) noexcept
      : link_(link),
        sensors_(sensors),
        commands_(commands),
        status_(status),
        refused_(refused),
        config_(config) {}

  /// Runs until `stop`; then sends the commands still queued, and a final zero command.
  /// Not real-time safe (the link's reads block): the I/O thread's body.
  void run(const std::atomic<bool>& stop);

  [[nodiscard]] std::uint64_t frames() const noexcept {
    return frames_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t write_failures() const noexcept {
    return write_failures_.load(std::memory_order_relaxed);
  }

 private:
  void send_pending();
  /// Spins (yielding) until a command is queued or `deadline_ns`.
  void wait_for_command(std::int64_t deadline_ns) const;
  void publish_status(bool force);

  hal::RobotLink& link_;
  rt::SpscQueue<SensorSample>& sensors_;
  rt::SpscQueue<hal::WheelCommand>& commands_;
  rt::SpscQueue<hal::LinkStatus>* status_;
  std::atomic<bool>* refused_;
  IoWorkerConfig config_;
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> write_failures_{0};
  std::uint32_t last_sequence_ = 0;
  std::int64_t last_answered_ns_ = 0;  ///< sensor_receive_ns of the last command recorded
  std::int64_t next_status_ns_ = 0;
  hal::LinkStatus last_status_{};
};

}  // namespace ddmr::runtime
