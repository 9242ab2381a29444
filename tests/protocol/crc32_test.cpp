#include "ddmr/protocol/crc32.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace ddmr::protocol {
namespace {

TEST(Crc32, CheckValueOfIsoHdlc) {
  // The catalogue check value of CRC-32/ISO-HDLC (as zlib's crc32).
  const char* text = "123456789";
  EXPECT_EQ(crc32(0, reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
  EXPECT_EQ(crc32(0, nullptr, 0), 0u);
  // "The quick brown fox jumps over the lazy dog" = 0x414FA339 (zlib).
  const char* fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32(0, reinterpret_cast<const std::uint8_t*>(fox), std::strlen(fox)), 0x414FA339u);
}

TEST(Crc32, ContinuesAcrossChunks) {
  const char* text = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(text);
  EXPECT_EQ(crc32(crc32(0, p, 4), p + 4, 5), 0xCBF43926u);
}

}  // namespace
}  // namespace ddmr::protocol
