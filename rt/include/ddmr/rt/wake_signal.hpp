#pragma once

// A wake-up that one thread gives another, on a Linux futex: the producer publishes its data
// (e.g. pushes into an SpscQueue) and then notify()s; the consumer sleeps in wait_until()
// until a notify or an absolute CLOCK_MONOTONIC deadline, whichever comes first. The state is
// one atomic word (a generation count), so there is no mutex and no priority inversion: a
// SCHED_FIFO thread may wait on it. One waiter; any number of notifiers.
//
// Lost wake-ups cannot happen: the waiter passes the generation it saw before it last looked
// at the data, and the kernel sleeps only while the word still holds it (FUTEX_WAIT compares
// and sleeps atomically). notify() makes the FUTEX_WAKE system call only when the waiter has
// announced itself, so a notify to a thread that is busy costs two atomic operations.

#include <atomic>
#include <cstdint>

namespace ddmr::rt {

class WakeSignal {
 public:
  WakeSignal() = default;
  WakeSignal(const WakeSignal&) = delete;
  WakeSignal& operator=(const WakeSignal&) = delete;

  /// Any thread, after publishing what the waiter is to see. `stamp_ns` (normally now on
  /// CLOCK_MONOTONIC) is kept for the waiter's latency record. Allocation-free; one system
  /// call when the waiter sleeps, none otherwise.
  void notify(std::int64_t stamp_ns) noexcept;

  /// The notifies so far (wrapping). The waiter reads it before it looks at the data, and
  /// passes it to wait_until. Real-time safe.
  [[nodiscard]] std::uint32_t generation() const noexcept {
    return generation_.load(std::memory_order_seq_cst);
  }

  /// The waiter: sleeps until generation() differs from `seen` (true) or CLOCK_MONOTONIC
  /// reaches `deadline_ns` (false). Returns at once when either holds already. Signals do not
  /// end the wait early. The one blocking call of a sensor-released loop: no allocation, no
  /// lock; one futex system call per sleep.
  bool wait_until(std::uint32_t seen, std::int64_t deadline_ns) noexcept;

  /// The stamp of the newest notify (0 before the first). Real-time safe.
  [[nodiscard]] std::int64_t last_stamp_ns() const noexcept {
    return stamp_ns_.load(std::memory_order_acquire);
  }

 private:
  std::atomic<std::uint32_t> generation_{0};  ///< the futex word
  std::atomic<std::uint32_t> waiting_{0};     ///< 1 while the waiter may be asleep
  std::atomic<std::int64_t> stamp_ns_{0};
};

}  // namespace ddmr::rt
