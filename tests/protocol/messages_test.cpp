#include "ddmr/protocol/messages.hpp"

#include <gtest/gtest.h>

#include "ddmr/protocol/frame.hpp"

namespace ddmr::protocol {
namespace {

TEST(Messages, SensorReportLayoutIsLittleEndianAsDocumented) {
  SensorReportMsg m{};
  m.mcu_time_us = 0x11223344u;
  m.left_counts = -2;         // FE FF FF FF
  m.right_counts = 28000;     // 60 6D 00 00
  m.imu_yaw_urad = -3141593;  // 27 10 D0 FF
  m.imu_yaw_rate_urad_s = 1;
  m.status = kStatImuValid | kStatCommandTimeout;
  m.last_command_seq = 0xBEEF;
  m.boot_tag = 0x1234;
  std::uint8_t p[kSensorReportBytes];
  ASSERT_EQ(pack_sensor_report(m, p), 26);
  const std::uint8_t expected[26] = {0x44, 0x33, 0x22, 0x11, 0xFE, 0xFF, 0xFF, 0xFF, 0x60,
                                     0x6D, 0x00, 0x00, 0x27, 0x10, 0xD0, 0xFF, 0x01, 0x00,
                                     0x00, 0x00, 0x03, 0x00, 0xEF, 0xBE, 0x34, 0x12};
  for (int i = 0; i < 26; ++i)
    EXPECT_EQ(p[i], expected[i]) << "byte " << i;
  SensorReportMsg back{};
  ASSERT_TRUE(unpack_sensor_report(p, 26, &back));
  EXPECT_EQ(back.left_counts, -2);
  EXPECT_EQ(back.imu_yaw_urad, -3141593);
  EXPECT_EQ(back.last_command_seq, 0xBEEF);
  EXPECT_EQ(back.boot_tag, 0x1234);
  EXPECT_FALSE(unpack_sensor_report(p, 24, &back));  // a protocol-1 report
}

TEST(Messages, HelloV2LayoutAndALongerHelloOfTheSameVersion) {
  HelloMsg h{kProtocolVersion,
             0,
             2,
             28000,
             kCapImu,
             100,
             0xA1B2C3D4u,
             0x01020304u,
             kResetWatchdog,
             kHelloCountsKept | kHelloMovingAtReset};
  std::uint8_t p[32] = {};
  ASSERT_EQ(pack_hello(h, p), 21);
  const std::uint8_t expected[21] = {2,    0,    2,    0x60, 0x6D, 0,    0,    0x01, 0x00, 100, 0,
                                     0xD4, 0xC3, 0xB2, 0xA1, 0x04, 0x03, 0x02, 0x01, 8,    3};
  for (int i = 0; i < 21; ++i)
    EXPECT_EQ(p[i], expected[i]) << "byte " << i;
  HelloMsg back{};
  // A newer firmware of the same protocol may append fields: they are ignored.
  ASSERT_TRUE(unpack_hello(p, 30, &back));
  EXPECT_EQ(back.boot_id, 0xA1B2C3D4u);
  EXPECT_EQ(back.count_epoch, 0x01020304u);
  EXPECT_EQ(back.reset_cause, kResetWatchdog);
  EXPECT_EQ(back.flags, kHelloCountsKept | kHelloMovingAtReset);
  EXPECT_FALSE(unpack_hello(p, 20, &back));
  // A protocol-1 HELLO (11 bytes) still names its version in byte 0.
  const std::uint8_t v1[11] = {1, 0, 1, 0x60, 0x6D, 0, 0, 1, 0, 100, 0};
  EXPECT_FALSE(unpack_hello(v1, 11, &back));
  EXPECT_EQ(hello_version(v1, 11), 1);
}

TEST(Messages, HelloAndCommandRoundTrip) {
  HelloMsg h{kProtocolVersion, 1, 2, 28000, kCapImu | kCapCommandWatchdog, 100, 7, 9, 0, 0};
  std::uint8_t p[32];
  ASSERT_EQ(pack_hello(h, p), kHelloBytes);
  HelloMsg hb{};
  ASSERT_TRUE(unpack_hello(p, kHelloBytes, &hb));
  EXPECT_EQ(hb.counts_per_rev, 28000u);
  EXPECT_EQ(hb.report_rate_hz, 100);
  WheelCommandMsg c{-12345, 67890};
  ASSERT_EQ(pack_wheel_command(c, p), kWheelCommandBytes);
  WheelCommandMsg cb{};
  ASSERT_TRUE(unpack_wheel_command(p, kWheelCommandBytes, &cb));
  EXPECT_EQ(cb.left_mrad_s, -12345);
  EXPECT_EQ(cb.right_mrad_s, 67890);
  StatusMsg s{kFaultCommandTimeout, kStatCommandTimeout, 7};
  ASSERT_EQ(pack_status(s, p), kStatusBytes);
  StatusMsg sb{};
  ASSERT_TRUE(unpack_status(p, kStatusBytes, &sb));
  EXPECT_EQ(sb.fault_code, kFaultCommandTimeout);
}

}  // namespace
}  // namespace ddmr::protocol
