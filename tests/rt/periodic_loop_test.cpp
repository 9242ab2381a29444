#include "ddmr/rt/periodic_loop.hpp"

#include <gtest/gtest.h>

#include <vector>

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

}  // namespace
}  // namespace ddmr::rt
