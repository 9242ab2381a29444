// The ROS 2 compatibility promise, byte for byte: a known geometry_msgs/PoseStamped
// serialized by the fastddsgen type must equal the CDR computed here by hand from the
// ROS 2 message definition (little-endian CDR with 8-byte alignment of doubles, as
// rmw_fastrtps writes it), and the type names must be rosidl's.

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ddmr/telemetry/gen/ros2_msgsPubSubTypes.h"
#include "ddmr/telemetry/ros2_messages.hpp"

namespace ddmr::telemetry {
namespace {

std::vector<std::uint8_t> le32(std::uint32_t v) {
  return {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
          static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)};
}

TEST(Ros2Cdr, PoseStampedMatchesHandComputedBytes) {
  geometry_msgs::msg::dds_::PoseStamped_ msg;
  msg.header().stamp().sec(1);
  msg.header().stamp().nanosec(2);
  msg.header().frame_id("odom");
  msg.pose().position().x(1.5);
  msg.pose().position().y(-2.0);
  msg.pose().orientation().w(1.0);

  std::vector<std::uint8_t> expected{0x00, 0x01, 0x00, 0x00};  // encapsulation: CDR_LE
  for (auto b : le32(1))
    expected.push_back(b);  // stamp.sec      @0
  for (auto b : le32(2))
    expected.push_back(b);  // stamp.nanosec  @4
  for (auto b : le32(5))
    expected.push_back(b);  // frame_id length with NUL @8
  for (char c : {'o', 'd', 'o', 'm', '\0'})
    expected.push_back(static_cast<std::uint8_t>(c));
  while ((expected.size() - 4) % 8 != 0)
    expected.push_back(0);                                   // pad @17 to 24 for a double
  const std::uint8_t x[8] = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};  // 1.5
  const std::uint8_t y[8] = {0, 0, 0, 0, 0, 0, 0x00, 0xC0};  // -2.0
  const std::uint8_t w[8] = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F};  // 1.0
  expected.insert(expected.end(), x, x + 8);
  expected.insert(expected.end(), y, y + 8);
  expected.insert(expected.end(), 8, 0);   // z
  expected.insert(expected.end(), 24, 0);  // orientation x, y, z
  expected.insert(expected.end(), w, w + 8);
  ASSERT_EQ(expected.size(), 84u);

  geometry_msgs::msg::dds_::PoseStamped_PubSubType type;
  EXPECT_STREQ(type.getName(), "geometry_msgs::msg::dds_::PoseStamped_");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&msg, &payload));
  ASSERT_EQ(payload.length, expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(payload.data[i], expected[i]) << "byte " << i;
  }
}

TEST(Ros2Cdr, TypeNamesAreRosidls) {
  EXPECT_STREQ(nav_msgs::msg::dds_::Odometry_PubSubType().getName(),
               "nav_msgs::msg::dds_::Odometry_");
  EXPECT_STREQ(builtin_interfaces::msg::dds_::Time_PubSubType().getName(),
               "builtin_interfaces::msg::dds_::Time_");
}

TEST(Ros2Messages, OdometryFromAState) {
  runtime::StateSample s;
  s.record.estimate = {1.0, 2.0, 3.14159265358979 / 2};
  s.record.command = {0.3, -0.1};
  const auto odom = to_odometry(s, 1'700'000'000'123'456'789ull);
  EXPECT_EQ(odom.header().stamp().sec(), 1'700'000'000);
  EXPECT_EQ(odom.header().stamp().nanosec(), 123'456'789u);
  EXPECT_EQ(odom.header().frame_id(), "odom");
  EXPECT_EQ(odom.child_frame_id(), "base_link");
  EXPECT_NEAR(odom.pose().pose().orientation().z(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(odom.pose().pose().orientation().w(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(odom.twist().twist().linear().x(), 0.3);
  EXPECT_EQ(odom.twist().twist().angular().z(), -0.1);
}

// geometry_msgs/PoseWithCovariance: "Row-major representation of the 6x6 covariance matrix",
// over (x, y, z, rotation about X, about Y, about Z): (i, j) is element 6 i + j.
TEST(Ros2Messages, OdometryCovarianceIsRowMajorOverXYZRollPitchYaw) {
  runtime::StateSample s;
  s.record.estimate_covariance = {1e-6, 2e-7, 3e-6, 4e-8, 5e-8, 6e-5};
  const auto odom = to_odometry(s, 0);
  const std::array<double, 36>& c = odom.pose().covariance();
  EXPECT_EQ(c[0], 1e-6);   // (x, x)
  EXPECT_EQ(c[1], 2e-7);   // (x, y)
  EXPECT_EQ(c[6], 2e-7);   // (y, x)
  EXPECT_EQ(c[7], 3e-6);   // (y, y)
  EXPECT_EQ(c[5], 4e-8);   // (x, yaw)
  EXPECT_EQ(c[30], 4e-8);  // (yaw, x)
  EXPECT_EQ(c[11], 5e-8);  // (y, yaw)
  EXPECT_EQ(c[31], 5e-8);  // (yaw, y)
  EXPECT_EQ(c[35], 6e-5);  // (yaw, yaw)
  // z, roll, pitch: not estimated, a large variance on the diagonal.
  EXPECT_EQ(c[14], kUnestimatedVariance);
  EXPECT_EQ(c[21], kUnestimatedVariance);
  EXPECT_EQ(c[28], kUnestimatedVariance);
  int others = 0;
  for (int i = 0; i < 36; ++i) {
    others += (i == 0 || i == 1 || i == 5 || i == 6 || i == 7 || i == 11 || i == 14 || i == 21 ||
               i == 28 || i == 30 || i == 31 || i == 35)
                  ? 0
                  : (c[i] != 0.0);
  }
  EXPECT_EQ(others, 0) << "every other cross term is 0";
  // The twist is the command: unknown covariance, -1 in element 0.
  EXPECT_EQ(odom.twist().covariance()[0], -1.0);
  EXPECT_EQ(odom.twist().covariance()[7], 0.0);
}

}  // namespace
}  // namespace ddmr::telemetry
