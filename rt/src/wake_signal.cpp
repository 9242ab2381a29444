#include "ddmr/rt/wake_signal.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <ctime>

#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::rt {
namespace {

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t) &&
                  std::atomic<std::uint32_t>::is_always_lock_free,
              "the futex word must be a plain 32-bit word");

std::uint32_t* word(std::atomic<std::uint32_t>& a) noexcept {
  return reinterpret_cast<std::uint32_t*>(&a);
}

}  // namespace

void WakeSignal::notify(std::int64_t stamp_ns) noexcept {
  stamp_ns_.store(stamp_ns, std::memory_order_release);
  // seq_cst on both sides (here: bump, then read waiting_; the waiter: set waiting_, then
  // read the generation) means at least one of the two sees the other's write: either the
  // waiter sees the new generation and does not sleep, or this sees it waiting and wakes it.
  generation_.fetch_add(1, std::memory_order_seq_cst);
  if (waiting_.load(std::memory_order_seq_cst) != 0) {
    syscall(SYS_futex, word(generation_), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
  }
}

bool WakeSignal::wait_until(std::uint32_t seen, std::int64_t deadline_ns) noexcept {
  // FUTEX_WAIT_BITSET takes an absolute timeout, on CLOCK_MONOTONIC unless
  // FUTEX_CLOCK_REALTIME is given: the deadline is the loop's own clock, with no drift from
  // converting it into a relative one.
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  waiting_.store(1, std::memory_order_seq_cst);
  bool notified = false;
  for (;;) {
    if (generation_.load(std::memory_order_seq_cst) != seen) {
      notified = true;
      break;
    }
    if (monotonic_ns() >= deadline_ns) {
      break;
    }
    const long r = syscall(SYS_futex, word(generation_), FUTEX_WAIT_BITSET_PRIVATE, seen, &deadline,
                           nullptr, FUTEX_BITSET_MATCH_ANY);
    if (r != 0 && errno == ETIMEDOUT) {
      notified = generation_.load(std::memory_order_seq_cst) != seen;
      break;
    }
    // 0 (woken), EAGAIN (the word changed before the sleep) or EINTR: look again.
  }
  waiting_.store(0, std::memory_order_relaxed);
  return notified;
}

}  // namespace ddmr::rt
