#include "ddmr/protocol/messages.hpp"

#include <gtest/gtest.h>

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
  std::uint8_t p[kSensorReportBytes];
  ASSERT_EQ(pack_sensor_report(m, p), 24);
  const std::uint8_t expected[24] = {0x44, 0x33, 0x22, 0x11, 0xFE, 0xFF, 0xFF, 0xFF,
                                     0x60, 0x6D, 0x00, 0x00, 0x27, 0x10, 0xD0, 0xFF,
                                     0x01, 0x00, 0x00, 0x00, 0x03, 0x00, 0xEF, 0xBE};
  for (int i = 0; i < 24; ++i)
    EXPECT_EQ(p[i], expected[i]) << "byte " << i;
  SensorReportMsg back{};
  ASSERT_TRUE(unpack_sensor_report(p, 24, &back));
  EXPECT_EQ(back.left_counts, -2);
  EXPECT_EQ(back.imu_yaw_urad, -3141593);
  EXPECT_EQ(back.last_command_seq, 0xBEEF);
  EXPECT_FALSE(unpack_sensor_report(p, 23, &back));
}

TEST(Messages, HelloAndCommandRoundTrip) {
  HelloMsg h{1, 1, 2, 28000, kCapImu | kCapCommandWatchdog, 100};
  std::uint8_t p[16];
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
