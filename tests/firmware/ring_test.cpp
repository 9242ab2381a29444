#include "ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>

// The firmware UARTs' rings (firmware/src/ring.hpp): N - 1 bytes, FIFO, full drops.
namespace ddmr::firmware {
namespace {

TEST(Ring, HoldsNMinusOneBytesAndDropsWhenFull) {
  Ring<8> r{};
  EXPECT_EQ(r.free_slots(), 7);
  for (std::uint8_t i = 0; i < 7; ++i)
    EXPECT_TRUE(r.push(i));
  EXPECT_EQ(r.free_slots(), 0);
  EXPECT_FALSE(r.push(99));  // dropped, the ring unchanged
  std::uint8_t b = 0;
  for (std::uint8_t i = 0; i < 7; ++i) {
    ASSERT_TRUE(r.pop(&b));
    EXPECT_EQ(b, i);
  }
  EXPECT_FALSE(r.pop(&b));
  EXPECT_EQ(r.free_slots(), 7);
}

TEST(Ring, FifoAcrossManyWraps) {
  Ring<128> r{};  // the host rings' size
  std::uint8_t next_in = 0;
  std::uint8_t next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int n = 1 + round % 127;
    for (int i = 0; i < n; ++i)
      ASSERT_TRUE(r.push(next_in++));
    EXPECT_EQ(r.free_slots(), 127 - n);
    std::uint8_t b = 0;
    while (r.pop(&b))
      ASSERT_EQ(b, next_out++);
  }
  EXPECT_EQ(next_in, next_out);
}

}  // namespace
}  // namespace ddmr::firmware
