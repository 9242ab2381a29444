#include "schedule.hpp"

#include <gtest/gtest.h>

#include <cstdint>

// The firmware main loop's timing rules (firmware/src/schedule.hpp): deadlines and the
// command watchdog across the 49.7-day wrap of millis().
namespace ddmr::firmware {
namespace {

constexpr std::uint32_t kWrap = 0xFFFFFFFFu;  // millis() just before it wraps (49.7 days)

TEST(Schedule, DeadlineReachedAtAndAfterItOnly) {
  EXPECT_FALSE(deadline_reached(4, 5));
  EXPECT_TRUE(deadline_reached(5, 5));
  EXPECT_TRUE(deadline_reached(6, 5));
}

TEST(Schedule, DeadlineSurvivesTheMillisWrap) {
  // A deadline past the wrap is not reached before it, and is after it.
  const std::uint32_t deadline = kWrap + kControlPeriodMs;  // wraps to 4
  EXPECT_FALSE(deadline_reached(kWrap - 1, deadline));
  EXPECT_FALSE(deadline_reached(kWrap, deadline));
  EXPECT_FALSE(deadline_reached(3, deadline));
  EXPECT_TRUE(deadline_reached(4, deadline));
  // A deadline just before the wrap, seen just after it: late, not 49.7 days early.
  EXPECT_TRUE(deadline_reached(2, kWrap - 1));
}

TEST(Schedule, PeriodsAdvanceWithoutDriftAcrossTheWrap) {
  // The loop's pattern: poll every millisecond, advance the deadline by the period.
  std::uint32_t next = kWrap - 20;
  int passes = 0;
  for (std::uint32_t now = kWrap - 20, i = 0; i < 1000; ++now, ++i) {
    if (deadline_reached(now, next)) {
      next += kControlPeriodMs;
      ++passes;
    }
  }
  EXPECT_EQ(passes, 1000 / kControlPeriodMs);
}

TEST(Schedule, CommandWatchdog) {
  EXPECT_TRUE(command_timed_out(false, 0, 0));  // before the first command: motors off
  EXPECT_TRUE(command_timed_out(false, 1000, 1000));
  EXPECT_FALSE(command_timed_out(true, 1000, 1000));
  EXPECT_FALSE(command_timed_out(true, 1000 + kCommandTimeoutMs, 1000));  // exactly 200 ms
  EXPECT_TRUE(command_timed_out(true, 1000 + kCommandTimeoutMs + 1, 1000));
  // Across the wrap: a command 10 ms before it is 20 ms old 10 ms after it.
  EXPECT_FALSE(command_timed_out(true, 9, kWrap - 10));
  EXPECT_TRUE(command_timed_out(true, kCommandTimeoutMs, kWrap - 10));
}

TEST(Schedule, ImuFreshNeedsAPacketAndARecentOne) {
  EXPECT_FALSE(imu_fresh(0, 0, 0));  // no packet ever (g_last_imu_ms starts at 0)
  EXPECT_TRUE(imu_fresh(50, 0, 1));
  EXPECT_TRUE(imu_fresh(kImuTimeoutMs - 1, 0, 1));
  EXPECT_FALSE(imu_fresh(kImuTimeoutMs, 0, 1));
  EXPECT_TRUE(imu_fresh(5, kWrap - 5, 3));  // across the wrap
}

TEST(Schedule, RatesAreThoseHelloAnnounces) {
  EXPECT_EQ(1000 / kReportPeriodMs, 100);  // HELLO report_rate_hz
  EXPECT_EQ(1000 / kControlPeriodMs, 200);
  EXPECT_LT(kControlPeriodMs, kCommandTimeoutMs);  // the watchdog is checked in time
}

}  // namespace
}  // namespace ddmr::firmware
