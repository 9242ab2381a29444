#pragma once

// The sensor / I/O thread: it owns the HAL. It reads sensor frames and pushes them to the
// control thread, and sends the commands the control thread pushes back. Normal priority;
// it may block in the link's read (with a short timeout).

#include <atomic>
#include <cstdint>

#include "ddmr/hal/robot_link.hpp"
#include "ddmr/rt/spsc_queue.hpp"

namespace ddmr::runtime {

class IoWorker {
 public:
  IoWorker(hal::RobotLink& link, rt::SpscQueue<hal::SensorFrame>& sensors,
           rt::SpscQueue<hal::WheelCommand>& commands) noexcept
      : link_(link), sensors_(sensors), commands_(commands) {}

  /// Runs until `stop`; then sends the commands still queued, and a final zero command.
  void run(const std::atomic<bool>& stop);

  [[nodiscard]] std::uint64_t frames() const noexcept {
    return frames_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t write_failures() const noexcept {
    return write_failures_.load(std::memory_order_relaxed);
  }

 private:
  void send_pending();

  hal::RobotLink& link_;
  rt::SpscQueue<hal::SensorFrame>& sensors_;
  rt::SpscQueue<hal::WheelCommand>& commands_;
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> write_failures_{0};
  std::uint32_t last_sequence_ = 0;
};

}  // namespace ddmr::runtime
