#include "ddmr/protocol/cobs.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace ddmr::protocol {
namespace {

std::vector<std::uint8_t> encode(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(cobs_max_encoded(in.size()));
  out.resize(cobs_encode(in.data(), in.size(), out.data(), out.size()));
  return out;
}

// The examples of the COBS paper / Wikipedia's table.
TEST(Cobs, PublishedExamples) {
  EXPECT_EQ(encode({0x00}), (std::vector<std::uint8_t>{0x01, 0x01}));
  EXPECT_EQ(encode({0x00, 0x00}), (std::vector<std::uint8_t>{0x01, 0x01, 0x01}));
  EXPECT_EQ(encode({0x00, 0x11, 0x00}), (std::vector<std::uint8_t>{0x01, 0x02, 0x11, 0x01}));
  EXPECT_EQ(encode({0x11, 0x22, 0x00, 0x33}),
            (std::vector<std::uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(encode({0x11, 0x22, 0x33, 0x44}),
            (std::vector<std::uint8_t>{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(encode({0x11, 0x00, 0x00, 0x00}),
            (std::vector<std::uint8_t>{0x02, 0x11, 0x01, 0x01, 0x01}));
  std::vector<std::uint8_t> run(254);
  for (int i = 0; i < 254; ++i)
    run[i] = static_cast<std::uint8_t>(i + 1);
  const auto e = encode(run);
  ASSERT_EQ(e.size(), 256u);  // 0xFF, 254 bytes, then a final 0x01
  EXPECT_EQ(e[0], 0xFF);
  EXPECT_EQ(e[255], 0x01);
}

TEST(Cobs, RoundTripsRandomData) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> in(rng() % 600);
    for (auto& b : in)
      b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    const auto e = encode(in);
    for (auto b : e)
      ASSERT_NE(b, 0);
    std::vector<std::uint8_t> out(in.size() + 1);
    const int n = cobs_decode(e.data(), e.size(), out.data(), out.size());
    ASSERT_EQ(n, static_cast<int>(in.size()));
    out.resize(static_cast<std::size_t>(n));
    ASSERT_EQ(out, in);
  }
}

TEST(Cobs, RejectsInvalidEncodings) {
  std::uint8_t out[16];
  const std::uint8_t zero_inside[] = {0x03, 0x11, 0x00};
  EXPECT_EQ(cobs_decode(zero_inside, 3, out, sizeof out), -1);
  const std::uint8_t runs_past_end[] = {0x05, 0x11, 0x22};
  EXPECT_EQ(cobs_decode(runs_past_end, 3, out, sizeof out), -1);
  const std::uint8_t fits[] = {0x05, 1, 2, 3, 4};
  EXPECT_EQ(cobs_decode(fits, 5, out, 3), -1);  // output too small
  std::uint8_t small[2];
  const std::uint8_t in[] = {1, 2, 3};
  EXPECT_EQ(cobs_encode(in, 3, small, sizeof small), 0u);
}

}  // namespace
}  // namespace ddmr::protocol
