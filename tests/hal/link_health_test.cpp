#include "ddmr/hal/link_health.hpp"

#include <gtest/gtest.h>

// The one link health rule, by the age of the newest frame: ok below the degraded threshold,
// lost from the lost threshold, degraded between (defaults 50 ms and 250 ms, run.*).

namespace ddmr::hal {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(LinkHealth, ByTheAgeOfTheNewestFrameAgainstTheRunsThresholds) {
  const LinkHealthThresholds t;  // degraded 50 ms, lost 250 ms
  EXPECT_EQ(link_health(0, t), LinkHealth::kOk);
  EXPECT_EQ(link_health(50 * kMs - 1, t), LinkHealth::kOk);
  EXPECT_EQ(link_health(50 * kMs, t), LinkHealth::kDegraded);
  EXPECT_EQ(link_health(250 * kMs - 1, t), LinkHealth::kDegraded);
  EXPECT_EQ(link_health(250 * kMs, t), LinkHealth::kLost);
  const LinkHealthThresholds tight{10 * kMs, 20 * kMs};
  EXPECT_EQ(link_health(15 * kMs, tight), LinkHealth::kDegraded);
  EXPECT_EQ(link_health(20 * kMs, tight), LinkHealth::kLost);
  static_assert(link_health(300 * kMs, LinkHealthThresholds{}) == LinkHealth::kLost);
}

}  // namespace
}  // namespace ddmr::hal
