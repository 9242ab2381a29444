#include "ddmr/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

namespace ddmr::rt {
namespace {

TEST(LatencyHistogram, OneMicrosecondBucketsAndOverflow) {
  LatencyHistogram h(100);
  h.record_ns(0);
  h.record_ns(999);      // bucket 0
  h.record_ns(1000);     // bucket 1
  h.record_ns(99'999);   // bucket 99
  h.record_ns(100'000);  // overflow
  h.record_ns(-5);       // early: counts as 0
  EXPECT_EQ(h.count(), 6u);
  EXPECT_EQ(h.bucket(0), 3u);
  EXPECT_EQ(h.bucket(1), 1u);
  EXPECT_EQ(h.bucket(99), 1u);
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.max_ns(), 100'000);
  EXPECT_EQ(h.min_ns(), 0);
}

TEST(LatencyHistogram, PercentilesOfAKnownDistribution) {
  LatencyHistogram h(1000);
  // 1000 samples: 10 us x 900, 50 us x 90, 200 us x 9, 900 us x 1.
  for (int i = 0; i < 900; ++i)
    h.record_ns(10'500);
  for (int i = 0; i < 90; ++i)
    h.record_ns(50'500);
  for (int i = 0; i < 9; ++i)
    h.record_ns(200'500);
  h.record_ns(900'500);
  EXPECT_EQ(h.percentile_us(0.5), 11.0);  // upper edge of the 10 us bucket
  EXPECT_EQ(h.percentile_us(0.9), 11.0);
  EXPECT_EQ(h.percentile_us(0.99), 51.0);
  EXPECT_EQ(h.percentile_us(0.999), 201.0);
  EXPECT_EQ(h.percentile_us(1.0), 901.0);
  EXPECT_NEAR(h.mean_ns(), (900 * 10'500.0 + 90 * 50'500.0 + 9 * 200'500.0 + 900'500.0) / 1000,
              1e-6);
}

TEST(LatencyHistogram, OverflowReportsTheMaximum) {
  LatencyHistogram h(10);
  h.record_ns(1'000);
  h.record_ns(123'456);
  EXPECT_NEAR(h.percentile_us(1.0), 123.456, 1e-9);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_us(0.5), 0.0);
}

}  // namespace
}  // namespace ddmr::rt
