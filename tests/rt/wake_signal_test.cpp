#include "ddmr/rt/wake_signal.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "ddmr/rt/monotonic_clock.hpp"

namespace ddmr::rt {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

TEST(WakeSignal, ANotifyBeforeTheWaitIsNotLost) {
  WakeSignal s;
  const std::uint32_t seen = s.generation();
  s.notify(1234);  // between the waiter's look at its data and its wait
  // The deadline is far: returning at once is the only way this test ends quickly, and
  // returning true is the only way it passes.
  EXPECT_TRUE(s.wait_until(seen, monotonic_ns() + 600 * kSecond));
  EXPECT_EQ(s.last_stamp_ns(), 1234);
  EXPECT_EQ(s.generation(), seen + 1);
}

TEST(WakeSignal, TheDeadlineEndsAWaitWithoutANotify) {
  WakeSignal s;
  const std::int64_t deadline = monotonic_ns() + 20'000'000;
  EXPECT_FALSE(s.wait_until(s.generation(), deadline));
  // Never early (the wait is on the same clock, absolute); how late is the machine's.
  EXPECT_GE(monotonic_ns(), deadline);
  // A deadline already past returns at once.
  EXPECT_FALSE(s.wait_until(s.generation(), deadline - kSecond));
}

TEST(WakeSignal, ANotifyFromAnotherThreadWakesASleepingWaiter) {
  WakeSignal s;
  std::atomic<int> data{0};
  std::atomic<bool> woke{false};
  std::atomic<bool> about_to_wait{false};
  std::thread waiter([&] {
    const std::uint32_t seen = s.generation();
    about_to_wait.store(true);
    // Ten minutes: only a notify ends this wait within the test's time.
    woke.store(s.wait_until(seen, monotonic_ns() + 600 * kSecond));
  });
  while (!about_to_wait.load()) {
    std::this_thread::yield();
  }
  data.store(42, std::memory_order_relaxed);
  s.notify(monotonic_ns());
  waiter.join();
  EXPECT_TRUE(woke.load());
  EXPECT_EQ(data.load(std::memory_order_relaxed), 42);
}

// Many hand-overs, each waited for: every notify wakes the waiter exactly once, none is lost
// whichever side gets there first (a lost one would hang the waiter until its deadline, and
// the counts would disagree).
TEST(WakeSignal, EveryHandOverOfAPingPongArrives) {
  constexpr int kRounds = 5000;
  WakeSignal to_waiter;
  std::atomic<int> published{0};
  std::atomic<int> taken{0};
  int timeouts = 0;
  std::thread waiter([&] {
    for (int k = 1; k <= kRounds; ++k) {
      for (;;) {
        const std::uint32_t seen = to_waiter.generation();
        if (published.load(std::memory_order_acquire) >= k) {
          break;
        }
        if (!to_waiter.wait_until(seen, monotonic_ns() + 60 * kSecond)) {
          ++timeouts;
        }
      }
      taken.store(k, std::memory_order_release);
    }
  });
  for (int k = 1; k <= kRounds; ++k) {
    published.store(k, std::memory_order_release);
    to_waiter.notify(monotonic_ns());
    while (taken.load(std::memory_order_acquire) < k) {
      std::this_thread::yield();
    }
  }
  waiter.join();
  EXPECT_EQ(taken.load(), kRounds);
  EXPECT_EQ(timeouts, 0);
  EXPECT_EQ(to_waiter.generation(), static_cast<std::uint32_t>(kRounds));
}

}  // namespace
}  // namespace ddmr::rt
