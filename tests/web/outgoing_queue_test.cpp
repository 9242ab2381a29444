#include "ddmr/web/outgoing_queue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace ddmr::web {
namespace {

SharedMessage msg(int i) {
  return std::make_shared<const std::string>(std::to_string(i));
}

TEST(OutgoingQueue, KeepsOrderUpToItsCapacity) {
  OutgoingQueue q(3);
  EXPECT_TRUE(q.push(msg(1)));
  EXPECT_TRUE(q.push(msg(2)));
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(*q.pop(), "1");
  EXPECT_EQ(*q.pop(), "2");
  EXPECT_EQ(q.pop(), nullptr);
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(OutgoingQueue, WhenFullDropsTheOldestAndCountsIt) {
  OutgoingQueue q(3);
  for (int i = 1; i <= 3; ++i) {
    EXPECT_TRUE(q.push(msg(i)));
  }
  EXPECT_FALSE(q.push(msg(4)));
  EXPECT_FALSE(q.push(msg(5)));
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(*q.pop(), "3");
  EXPECT_EQ(*q.pop(), "4");
  EXPECT_EQ(*q.pop(), "5");
}

TEST(OutgoingQueue, RefusesAZeroCapacity) {
  EXPECT_THROW(OutgoingQueue(0), std::invalid_argument);
}

// A producer and a consumer at once: every message is either delivered, in order, or counted.
TEST(OutgoingQueue, ConcurrentPushAndPopLoseNothingUncounted) {
  OutgoingQueue q(16);
  constexpr int kCount = 200'000;
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (int i = 0; i < kCount; ++i) {
      q.push(msg(i));
    }
    done.store(true);
  });
  std::uint64_t received = 0;
  int last = -1;
  bool in_order = true;
  for (;;) {
    const bool finished = done.load();
    if (SharedMessage m = q.pop()) {
      const int v = std::stoi(*m);
      in_order = in_order && v > last;
      last = v;
      ++received;
    } else if (finished) {
      break;
    }
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(last, kCount - 1);
  EXPECT_EQ(received + q.dropped(), static_cast<std::uint64_t>(kCount));
}

}  // namespace
}  // namespace ddmr::web
