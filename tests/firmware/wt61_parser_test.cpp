#include "wt61_parser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ddmr::firmware {
namespace {

std::vector<std::uint8_t> packet(std::uint8_t type, std::int16_t a, std::int16_t b,
                                 std::int16_t c) {
  std::vector<std::uint8_t> p{0x55, type};
  for (std::int16_t v : {a, b, c, std::int16_t{0}}) {
    p.push_back(static_cast<std::uint8_t>(v & 0xFF));
    p.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
  }
  std::uint8_t sum = 0;
  for (auto x : p)
    sum = static_cast<std::uint8_t>(sum + x);
  p.push_back(sum);
  return p;
}

TEST(Wt61Parser, DecodesYawAndRate) {
  Wt61Parser parser;
  // Yaw 16384 = 90 deg; z rate 16384 = 1000 deg/s.
  bool angle = false;
  for (auto b : packet(0x52, 0, 0, 16384))
    angle = parser.feed(b) || angle;
  EXPECT_FALSE(angle);
  for (auto b : packet(0x53, 100, -100, 16384))
    angle = parser.feed(b) || angle;
  EXPECT_TRUE(angle);
  EXPECT_NEAR(parser.yaw_urad(), 1570796, 2);
  EXPECT_NEAR(parser.yaw_rate_urad_s(), 1000.0 * M_PI / 180.0 * 1e6, 20);
  EXPECT_EQ(parser.packets(), 2u);
}

TEST(Wt61Parser, RejectsBadChecksumsAndResyncs) {
  Wt61Parser parser;
  auto bad = packet(0x53, 0, 0, 1000);
  bad[10] ^= 1;
  for (auto b : {std::uint8_t{0x12}, std::uint8_t{0x34}})
    (void)parser.feed(b);  // noise
  for (auto b : bad)
    (void)parser.feed(b);
  EXPECT_EQ(parser.bad_checksums(), 1u);
  bool angle = false;
  for (auto b : packet(0x53, 0, 0, -16384))
    angle = parser.feed(b) || angle;
  EXPECT_TRUE(angle);
  EXPECT_NEAR(parser.yaw_urad(), -1570796, 2);
}

}  // namespace
}  // namespace ddmr::firmware
