#include "ddmr/rt/periodic_loop.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "ddmr/rt/spsc_queue.hpp"
#include "ddmr/rt/wake_signal.hpp"

namespace ddmr::rt {
namespace {

TEST(PeriodicLoop, NextReleaseCountsEveryMissedReleaseAndKeepsThePhase) {
  PeriodicLoop loop({1'000'000, OverrunPolicy::kSkipKeepPhase, 100});
  EXPECT_EQ(loop.next_release(0, 400'000), 1'000'000);  // on time
  EXPECT_EQ(loop.overruns(), 0u);
  // A cycle released at 0 that ends at 3.5 ms missed the releases at 1, 2 and 3 ms.
  EXPECT_EQ(loop.next_release(0, 3'500'000), 4'000'000);
  EXPECT_EQ(loop.overruns(), 3u);
  // Ending exactly on a release does not miss it.
  EXPECT_EQ(loop.next_release(4'000'000, 5'000'000), 5'000'000);
  EXPECT_EQ(loop.overruns(), 3u);
}

TEST(PeriodicLoop, CatchUpRunsMissedCyclesBackToBack) {
  PeriodicLoop loop({1'000'000, OverrunPolicy::kCatchUp, 100});
  EXPECT_EQ(loop.next_release(0, 3'500'000), 1'000'000);
  EXPECT_EQ(loop.overruns(), 3u);
}

// A real loop with a 3-period stall injected in cycle 10: exactly 3 overruns, and every
// planned wake time afterwards still on the original grid.
TEST(PeriodicLoop, InjectedStallOfThreePeriods) {
  constexpr std::int64_t kPeriod = 20'000'000;  // 20 ms: margins of 10 ms either side (a noisy VM)
  PeriodicLoop loop({kPeriod, OverrunPolicy::kSkipKeepPhase, 1000});
  std::vector<std::int64_t> planned;
  std::atomic<bool> stop{false};
  loop.run(
      [&](const CycleInfo& info) {
        planned.push_back(info.planned_ns);
        if (info.index == 10) {
          sleep_until_ns(info.planned_ns + 3 * kPeriod + kPeriod / 2);
        }
        return info.index < 20;
      },
      stop);
  // The stall skips exactly 3 periods; a loaded machine (stress-ng beside the suite, qemu)
  // may preempt this normal-priority thread and skip more elsewhere, so those are allowed,
  // but never a shorter skip at the stall and never a lost phase.
  EXPECT_GE(loop.overruns(), 3u);
  ASSERT_EQ(planned.size(), 21u);
  for (std::size_t i = 1; i < planned.size(); ++i) {
    const std::int64_t step = planned[i] - planned[i - 1];
    if (i == 11) {
      EXPECT_GE(step, 4 * kPeriod) << "the stall of cycle 10 did not skip 3 periods";
    } else {
      EXPECT_GE(step, kPeriod) << "cycle " << i;
    }
    EXPECT_EQ(step % kPeriod, 0) << "cycle " << i;
    EXPECT_EQ((planned[i] - planned[0]) % kPeriod, 0) << "phase lost at cycle " << i;
  }
  // Every skipped period is one overrun: the count and the grid agree.
  EXPECT_EQ(static_cast<std::int64_t>(loop.overruns()),
            (planned.back() - planned.front()) / kPeriod - 20);
  EXPECT_EQ(loop.cycles(), 21u);
  EXPECT_EQ(loop.wake_latency().count(), 21u);
  EXPECT_GE(loop.exec_time().max_ns(), 3 * kPeriod);
}

TEST(PeriodicLoop, StopsWhenAsked) {
  PeriodicLoop loop({1'000'000, OverrunPolicy::kSkipKeepPhase, 100});
  std::atomic<bool> stop{false};
  int n = 0;
  loop.run(
      [&](const CycleInfo&) {
        if (++n == 5) {
          stop.store(true);
        }
        return true;
      },
      stop);
  EXPECT_EQ(n, 5);
}

// The sensor-released loop: each event releases one cycle with its data; without events
// the watchdog releases one watchdog_ns after the last event's stamp and then one every
// period, on that grid, until an event comes again; a notify whose data an earlier cycle
// already took releases nothing. (A loaded machine may slip watchdog cycles in between the
// events; the rules hold for every cycle wherever they fall.)
TEST(PeriodicLoop, EventsReleaseCyclesAndTheWatchdogTheRest) {
  constexpr std::int64_t kPeriod = 10'000'000;
  constexpr std::int64_t kWatchdog = 15'000'000;
  constexpr std::int64_t kMinInterval = kPeriod / 2;
  PeriodicLoop loop({kPeriod, OverrunPolicy::kSkipKeepPhase, 1000});
  WakeSignal signal;
  SpscQueue<int> events(16);
  std::atomic<int> last_seen{0};
  std::atomic<int> quiet_cycles{0};  ///< watchdog cycles since the last event's cycle
  std::vector<CycleInfo> cycles;
  std::vector<int> seen;
  std::atomic<bool> stop{false};
  std::thread control([&] {
    loop.run_triggered(
        signal, kWatchdog, kMinInterval, [&] { return events.size_approx() > 0; },
        [&](const CycleInfo& info) {
          int e = 0;
          const bool fresh = events.pop_latest(e) > 0;
          seen.push_back(fresh ? e : 0);
          cycles.push_back(info);
          quiet_cycles.store(fresh ? 0 : quiet_cycles.load() + 1);
          if (fresh) {
            last_seen.store(e, std::memory_order_release);
          }
          return e != 4;
        },
        stop);
  });
  for (int e = 1; e <= 3; ++e) {
    ASSERT_TRUE(events.try_push(e));
    signal.notify(monotonic_ns());
    while (last_seen.load(std::memory_order_acquire) < e) {
      std::this_thread::yield();
    }
  }
  signal.notify(monotonic_ns());  // no data: this notify must not release a cycle
  while (quiet_cycles.load() < 3) {
    std::this_thread::yield();
  }
  ASSERT_TRUE(events.try_push(4));
  signal.notify(monotonic_ns());
  control.join();

  std::vector<int> events_seen;
  int quiet_after_third = 0;
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    const CycleInfo& c = cycles[k];
    EXPECT_EQ(c.triggered, seen[k] != 0) << "an event's cycle is released by it, cycle " << k;
    EXPECT_GE(c.woke_ns, c.planned_ns) << k;
    if (seen[k] != 0) {
      events_seen.push_back(seen[k]);
    } else if (k > 0) {
      const CycleInfo& p = cycles[k - 1];
      if (p.triggered) {
        // watchdog_ns after the event that released the previous cycle (after the third
        // one, the stray notify, stamped later, did not move it), or whole periods later if
        // that cycle was preempted past it.
        EXPECT_GE(c.planned_ns - p.planned_ns, kWatchdog) << k;
        EXPECT_EQ((c.planned_ns - p.planned_ns - kWatchdog) % kPeriod, 0) << k;
      } else {
        EXPECT_GE(c.planned_ns - p.planned_ns, kPeriod) << k;
        EXPECT_EQ((c.planned_ns - p.planned_ns) % kPeriod, 0) << "phase, cycle " << k;
      }
      quiet_after_third += events_seen.size() == 3 ? 1 : 0;
    }
    if (k > 0) {  // dt as measured: this wake-up minus the previous one
      EXPECT_EQ(c.since_last_ns, c.woke_ns - cycles[k - 1].woke_ns);
      if (c.triggered) {
        EXPECT_GE(c.since_last_ns, kMinInterval) << "releases at least min_interval apart";
      }
    }
  }
  EXPECT_EQ(events_seen, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_GE(quiet_after_third, 3);
  EXPECT_EQ(loop.cycles(), cycles.size());
  EXPECT_EQ(loop.triggered_cycles(), 4u);
  EXPECT_EQ(loop.wake_latency().count(), cycles.size());
}

// A burst of events (the reports a held-up host finds buffered) releases one cycle per
// min_interval, each with the newest event: not one cycle per event microseconds apart.
TEST(PeriodicLoop, ABurstOfEventsJoinsOneReleaseAfterTheHoldOff) {
  constexpr std::int64_t kMinInterval = 200'000'000;  // long: the bursts below are far shorter
  PeriodicLoop loop({2 * kMinInterval, OverrunPolicy::kSkipKeepPhase, 1000});
  WakeSignal signal;
  SpscQueue<int> events(16);
  std::vector<CycleInfo> cycles;
  std::vector<int> seen;
  std::atomic<int> taken{0};
  std::atomic<bool> stop{false};
  std::thread control([&] {
    loop.run_triggered(
        signal, 60 * kMinInterval, kMinInterval, [&] { return events.size_approx() > 0; },
        [&](const CycleInfo& info) {
          int e = 0;
          seen.push_back(events.pop_latest(e) > 0 ? e : 0);
          cycles.push_back(info);
          taken.store(static_cast<int>(cycles.size()), std::memory_order_release);
          return cycles.size() < 2;
        },
        stop);
  });
  const std::int64_t started = monotonic_ns();
  for (int burst = 0; burst < 2; ++burst) {
    for (int e = 5 * burst + 1; e <= 5 * burst + 5; ++e) {
      ASSERT_TRUE(events.try_push(e));
      signal.notify(monotonic_ns());
    }
    while (taken.load(std::memory_order_acquire) < burst + 1) {
      std::this_thread::yield();
    }
  }
  control.join();
  ASSERT_EQ(cycles.size(), 2u);
  EXPECT_EQ(seen, (std::vector<int>{5, 10}));
  EXPECT_TRUE(cycles[0].triggered);
  EXPECT_TRUE(cycles[1].triggered);
  EXPECT_GE(cycles[0].woke_ns - started, 0);
  EXPECT_GE(cycles[1].woke_ns - cycles[0].woke_ns, kMinInterval);
  EXPECT_EQ(loop.triggered_cycles(), 2u);
}

TEST(PeriodicLoop, TheTriggeredLoopStopsWhenAskedWithoutEvents) {
  PeriodicLoop loop({1'000'000, OverrunPolicy::kSkipKeepPhase, 100});
  WakeSignal signal;
  std::atomic<bool> stop{false};
  int n = 0;
  loop.run_triggered(
      signal, 1'500'000, 500'000, [] { return false; },
      [&](const CycleInfo& info) {
        EXPECT_FALSE(info.triggered);
        if (++n == 3) {
          stop.store(true);
        }
        return true;
      },
      stop);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(loop.triggered_cycles(), 0u);
}

}  // namespace
}  // namespace ddmr::rt
