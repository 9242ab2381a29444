// The channels' CDR against bytes computed here by hand from the CDR rules (little-endian,
// the 4-byte encapsulation 00 01 00 00, each primitive aligned to its size from the byte
// after it; a string is its length with the NUL as uint32, its bytes and the NUL; a sequence
// its count as uint32, then its elements) and the ROS 2 message definitions. Decoding by
// Foxglove's own parsers is tests/foxglove/official_decoders_test.sh.

#include "ddmr/foxglove/channel_encoder.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace ddmr::foxglove {
namespace {

class Bytes {
 public:
  Bytes() : b_{0x00, 0x01, 0x00, 0x00} {}
  void align(std::size_t n) {
    while ((b_.size() - 4) % n != 0)
      b_.push_back(0);
  }
  void u32(std::uint32_t v) {
    align(4);
    for (int i = 0; i < 4; ++i)
      b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    align(8);
    for (int i = 0; i < 8; ++i)
      b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  [[nodiscard]] const CdrBuffer& bytes() const { return b_; }

 private:
  CdrBuffer b_;
};

telemetry::RobotState known_state() {
  telemetry::RobotState s;
  s.robot_id("r1");
  s.stamp_ns(1'700'000'000'250'000'000ull);
  s.cycle(42);
  s.x_m(1.5);
  s.y_m(-2.0);
  s.theta_rad(0.0);
  s.wheel_left_cmd_rad_s(3.0);
  s.wheel_right_cmd_rad_s(4.0);
  s.wheel_left_rad_s(2.5);
  s.wheel_right_rad_s(3.5);
  s.link_health(telemetry::LINK_HEALTH_DEGRADED);
  s.run_state(telemetry::RUN_STATE_TRACKING);
  return s;
}

TEST(ChannelEncoder, RobotStateIsTheIdlStructInOrder) {
  const telemetry::RobotState s = known_state();
  Bytes e;
  e.str("r1");
  e.u64(s.stamp_ns());
  e.u64(42);
  e.f64(0.0);  // t_s
  e.f64(0.0);  // progress
  e.f64(1.5);
  e.f64(-2.0);
  for (int i = 0; i < 15; ++i)
    e.f64(0.0);  // theta_rad, v, omega, ref x y theta v omega, e_x e_y e_theta e_m, kp ki kd
  e.f64(3.0);
  e.f64(4.0);
  e.f64(2.5);
  e.f64(3.5);
  e.u32(1);  // LINK_HEALTH_DEGRADED
  e.u32(1);  // RUN_STATE_TRACKING
  CdrBuffer out;
  encode_state(s, out);
  EXPECT_EQ(out, e.bytes());
}

TEST(ChannelEncoder, JointStateHasTheWheelsMeasuredThenCommanded) {
  Bytes e;
  e.u32(1'700'000'000);
  e.u32(250'000'000);
  e.str("r1/base_link");
  e.u32(4);
  for (const char* name : {"wheel_left", "wheel_right", "wheel_left_cmd", "wheel_right_cmd"})
    e.str(name);
  e.u32(0);  // position
  e.u32(4);  // velocity
  for (double v : {2.5, 3.5, 3.0, 4.0})
    e.f64(v);
  e.u32(0);  // effort
  CdrBuffer out;
  encode_wheels(known_state(), out);
  EXPECT_EQ(out, e.bytes());
}

TEST(ChannelEncoder, PathIsEveryPoseInOdom) {
  const std::vector<PathPose> poses{{1.0, 2.0, 0.0}, {3.0, 4.0, 0.0}};
  Bytes e;
  e.u32(5);
  e.u32(6);
  e.str("odom");
  e.u32(2);
  for (const PathPose& p : poses) {
    e.u32(5);
    e.u32(6);
    e.str("odom");
    for (double v : {p.x_m, p.y_m, 0.0, 0.0, 0.0, 0.0, 1.0})
      e.f64(v);  // position x y z, orientation x y z w
  }
  CdrBuffer out;
  encode_path(poses, 5'000'000'006ull, out);
  EXPECT_EQ(out, e.bytes());
}

TEST(ChannelEncoder, BufferCapacityIsReused) {
  CdrBuffer out;
  encode_state(known_state(), out);
  const auto* data = out.data();
  const std::size_t size = out.size();
  encode_state(known_state(), out);
  EXPECT_EQ(out.data(), data);
  EXPECT_EQ(out.size(), size);
}

TEST(ChannelEncoder, DiagnosticsLevelsFollowTheLink) {
  telemetry::LoopStats stats;
  stats.robot_id("r1");
  stats.link_state(telemetry::LINK_STATE_REFUSED);
  CdrBuffer out;
  encode_diagnostics(stats, out);
  // header: sec, nanosec, frame "" (4 + 1 bytes), pad to 16, status count, then the first
  // status: its level octet right after the count.
  ASSERT_GT(out.size(), 4u + 20u);
  EXPECT_EQ(out[4 + 16], 2u);  // two statuses
  EXPECT_EQ(out[4 + 20], static_cast<std::uint8_t>(DiagnosticLevel::kError));
}

TEST(ChannelEncoder, DispatchRefusesAChannelOfAnotherSource) {
  CdrBuffer out;
  EXPECT_THROW(encode_from_state(ChannelKind::kDiagnostics, known_state(), out),
               std::invalid_argument);
  EXPECT_THROW(encode_from_stats(ChannelKind::kOdometry, telemetry::LoopStats{}, out),
               std::invalid_argument);
  encode_from_state(ChannelKind::kWheels, known_state(), out);
  CdrBuffer direct;
  encode_wheels(known_state(), direct);
  EXPECT_EQ(out, direct);
}

}  // namespace
}  // namespace ddmr::foxglove
