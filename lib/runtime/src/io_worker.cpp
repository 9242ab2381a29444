#include "ddmr/runtime/io_worker.hpp"

namespace ddmr::runtime {

void IoWorker::send_pending() {
  hal::WheelCommand c;
  while (commands_.try_pop(c)) {
    last_sequence_ = c.sequence;
    if (!link_.write_command(c)) {
      write_failures_.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

void IoWorker::run(const std::atomic<bool>& stop) {
  constexpr std::int64_t kReadTimeoutNs = 500'000;  // keeps command latency under 0.5 ms
  hal::SensorFrame frame;
  while (!stop.load(std::memory_order_acquire)) {
    if (link_.read_sensor(frame, kReadTimeoutNs)) {
      frames_.fetch_add(1, std::memory_order_relaxed);
      (void)sensors_.try_push(frame);  // a full queue is counted in its drops
    }
    send_pending();
  }
  send_pending();
  hal::WheelCommand zero;
  zero.sequence = last_sequence_ + 1;
  (void)link_.write_command(zero);
}

}  // namespace ddmr::runtime
