#include "ddmr/rt/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

namespace ddmr::rt {
namespace {

struct Item {
  std::uint64_t value;
  char payload[56];  // 64 bytes in all, as the benchmark's items
};

TEST(SpscQueue, FifoOrderAndCapacity) {
  SpscQueue<int> q(3);
  EXPECT_EQ(q.capacity(), 3u);
  int out = 0;
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_TRUE(q.try_push(3));
  EXPECT_FALSE(q.try_push(4));  // full: dropped and counted
  EXPECT_EQ(q.drops(), 1u);
  EXPECT_EQ(q.size_approx(), 3u);
  EXPECT_TRUE(q.try_pop(out));
  EXPECT_EQ(out, 1);
  EXPECT_TRUE(q.try_push(5));  // wraps around
  for (int expected : {2, 3, 5}) {
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_EQ(q.high_water_mark(), 3u);
}

TEST(SpscQueue, HighWaterMarkIsExact) {
  SpscQueue<int> q(10);
  int out = 0;
  for (int round = 0; round < 5; ++round) {
    EXPECT_TRUE(q.try_push(round));
    EXPECT_TRUE(q.try_push(round));
    EXPECT_TRUE(q.try_pop(out));
    EXPECT_TRUE(q.try_pop(out));
  }
  EXPECT_EQ(q.high_water_mark(), 2u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_TRUE(q.try_push(i));
  }
  EXPECT_EQ(q.high_water_mark(), 2u);  // the consumer has not looked yet
  EXPECT_TRUE(q.try_pop(out));
  EXPECT_EQ(q.high_water_mark(), 7u);
  EXPECT_EQ(q.drops(), 0u);
}

TEST(SpscQueue, PopLatestKeepsTheNewest) {
  SpscQueue<int> q(8);
  int out = -1;
  EXPECT_EQ(q.pop_latest(out), 0u);
  EXPECT_EQ(out, -1);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(q.try_push(i));
  }
  EXPECT_EQ(q.pop_latest(out), 5u);
  EXPECT_EQ(out, 4);
}

TEST(SpscQueue, RejectsZeroCapacity) {
  EXPECT_THROW(SpscQueue<int>(0), std::invalid_argument);
}

// Two threads, a small queue, a million items: every item arrives once, in order.
// Run under the tsan preset as well (ctest --preset tsan -L rt).
TEST(SpscQueue, TwoThreadsDeliverEverythingInOrder) {
  constexpr std::uint64_t kItems = 1'000'000;
  SpscQueue<Item> q(64);
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      Item item{};
      item.value = i;
      item.payload[0] = static_cast<char>(i);
      if (q.try_push(item)) {
        ++i;
      }
    }
  });
  std::uint64_t expected = 0;
  bool in_order = true;
  Item item{};
  while (expected < kItems) {
    if (q.try_pop(item)) {
      in_order =
          in_order && item.value == expected && item.payload[0] == static_cast<char>(expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_FALSE(q.try_pop(item));
  EXPECT_LE(q.high_water_mark(), 64u);
  EXPECT_GT(q.drops(), 0u);  // the producer spun on a full queue at times
}

}  // namespace
}  // namespace ddmr::rt
