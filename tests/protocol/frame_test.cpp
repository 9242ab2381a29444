#include "ddmr/protocol/frame.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "ddmr/protocol/messages.hpp"

namespace ddmr::protocol {
namespace {

std::vector<std::uint8_t> report_frame(std::uint16_t seq) {
  SensorReportMsg m{};
  m.mcu_time_us = 1000u * seq;
  m.left_counts = seq * 7;
  m.right_counts = -seq * 5;
  m.imu_yaw_urad = seq * 1000 - 3'000'000;
  m.status = kStatImuValid;
  m.last_command_seq = static_cast<std::uint16_t>(seq - 1);
  std::uint8_t payload[kMaxPayload];
  const std::uint8_t n = pack_sensor_report(m, payload);
  std::vector<std::uint8_t> wire(kMaxWireFrame);
  wire.resize(encode_frame(kMsgSensorReport, seq, payload, n, wire.data(), wire.size()));
  return wire;
}

std::vector<Frame> decode_all(FrameDecoder& d, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> out;
  for (auto b : bytes) {
    if (d.feed(b) == kDecodeFrame) {
      out.push_back(d.frame());
    }
  }
  return out;
}

TEST(Frame, EncodesAndDecodesAHandComputedFrame) {
  // HEARTBEAT with uptime 0x04030201, sequence 0x0102: raw bytes
  // 02 30 02 01 04 | 01 02 03 04 | CRC-32 of the 9 bytes before it, little-endian.
  const std::uint8_t payload[] = {1, 2, 3, 4};
  std::uint8_t wire[kMaxWireFrame];
  const std::size_t n = encode_frame(kMsgHeartbeat, 0x0102, payload, 4, wire, sizeof wire);
  // No zero inside the raw frame here, so COBS adds one code byte (n + 1) at the front.
  ASSERT_EQ(n, 1u + 13u + 1u);
  EXPECT_EQ(wire[0], 14);  // 13 non-zero bytes follow
  const std::uint8_t expected_head[] = {0x02, 0x30, 0x02, 0x01, 0x04, 1, 2, 3, 4};
  EXPECT_EQ(std::memcmp(wire + 1, expected_head, 9), 0);
  EXPECT_EQ(wire[n - 1], 0);
  FrameDecoder d;
  const auto frames = decode_all(d, std::vector<std::uint8_t>(wire, wire + n));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].version, kProtocolVersion);
  EXPECT_EQ(frames[0].type, kMsgHeartbeat);
  EXPECT_EQ(frames[0].sequence, 0x0102);
  HeartbeatMsg hb{};
  ASSERT_TRUE(unpack_heartbeat(frames[0].payload, frames[0].length, &hb));
  EXPECT_EQ(hb.uptime_ms, 0x04030201u);
}

TEST(Frame, AStreamSplitAtEveryByteBoundaryDecodesIdentically) {
  std::vector<std::uint8_t> stream;
  for (std::uint16_t s = 1; s <= 20; ++s) {
    const auto f = report_frame(s);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder whole;
  const auto reference = decode_all(whole, stream);
  ASSERT_EQ(reference.size(), 20u);
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    FrameDecoder d;
    auto a = decode_all(d, std::vector<std::uint8_t>(stream.begin(), stream.begin() + cut));
    const auto b = decode_all(d, std::vector<std::uint8_t>(stream.begin() + cut, stream.end()));
    a.insert(a.end(), b.begin(), b.end());
    ASSERT_EQ(a.size(), reference.size()) << "cut at " << cut;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::memcmp(&a[i], &reference[i], sizeof(Frame)), 0) << "cut at " << cut;
    }
  }
}

TEST(Frame, TheNextFrameDecodesAfterAGarbageBurst) {
  std::mt19937 rng(11);
  std::vector<std::uint8_t> stream(1024);
  for (auto& b : stream)
    b = static_cast<std::uint8_t>(rng());
  const auto f = report_frame(42);
  stream.push_back(0);  // a receiver resyncs at the first delimiter
  stream.insert(stream.end(), f.begin(), f.end());
  FrameDecoder d;
  const auto frames = decode_all(d, stream);
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().sequence, 42);
  EXPECT_EQ(frames.back().type, kMsgSensorReport);
}

TEST(Frame, OversizeAndBadCrcAreCounted) {
  FrameDecoder d;
  for (int i = 0; i < 200; ++i)
    (void)d.feed(0x55);
  EXPECT_EQ(d.feed(0), kDecodeOversize);
  auto f = report_frame(5);
  f[3] ^= 0x40;  // one flipped bit
  DecodeResult last = kDecodeNone;
  for (auto b : f)
    last = d.feed(b);
  EXPECT_EQ(last, kDecodeCrcError);
  EXPECT_EQ(d.counters().oversize, 1u);
  EXPECT_EQ(d.counters().crc_errors, 1u);
  EXPECT_EQ(d.counters().frames_ok, 0u);
}

// 10^6 frames through a channel with 1 % byte substitution and 0.1 % drops and insertions.
// No corrupt frame may be accepted (each accepted frame is compared with what was sent
// under its sequence number), and at least 95 % of the frames that crossed untouched (with
// their delimiters) must be delivered: the ideal rate of a perfect decoder.
TEST(Frame, NoisyChannelAcceptsNoCorruptFrame) {
  constexpr int kFrames = 1'000'000;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FrameDecoder d;
  std::vector<std::vector<std::uint8_t>> sent_payload(65536);
  long accepted = 0;
  long corrupt_accepted = 0;
  long ideal = 0;
  bool previous_delimiter_intact = true;
  bool insert_pending = false;
  SensorReportMsg m{};
  for (int k = 0; k < kFrames; ++k) {
    const auto seq = static_cast<std::uint16_t>(k);
    m.mcu_time_us = static_cast<std::uint32_t>(k) * 10'000u;
    m.left_counts = static_cast<std::int32_t>(rng());
    m.right_counts = static_cast<std::int32_t>(rng());
    m.imu_yaw_urad = static_cast<std::int32_t>(rng() % 6'000'000);
    std::uint8_t payload[kMaxPayload];
    const std::uint8_t n = pack_sensor_report(m, payload);
    sent_payload[seq].assign(payload, payload + n);
    std::uint8_t wire[kMaxWireFrame];
    const std::size_t len = encode_frame(kMsgSensorReport, seq, payload, n, wire, sizeof wire);
    // A frame can only arrive if none of its bytes was hit, its delimiter arrived, and the
    // previous frame's delimiter arrived (else the two merge).
    bool body_touched = insert_pending;
    bool delimiter_ok = true;
    insert_pending = false;
    for (std::size_t i = 0; i < len; ++i) {
      const bool is_delimiter = i + 1 == len;
      std::uint8_t b = wire[i];
      const double r = u(rng);
      bool hit = false;
      if (r < 0.001) {  // dropped
        hit = true;
      } else if (r < 0.011) {  // substituted by a different byte
        b = static_cast<std::uint8_t>(b ^ (1 + rng() % 255));
        hit = true;
      }
      (is_delimiter ? delimiter_ok : body_touched) = is_delimiter ? !hit : (body_touched || hit);
      auto deliver = [&](std::uint8_t byte) {
        if (d.feed(byte) == kDecodeFrame) {
          ++accepted;
          const Frame& f = d.frame();
          const auto& truth = sent_payload[f.sequence];
          if (f.type != kMsgSensorReport || f.length != truth.size() ||
              std::memcmp(f.payload, truth.data(), truth.size()) != 0) {
            ++corrupt_accepted;
          }
        }
      };
      if (!(r < 0.001)) {
        deliver(b);
      }
      if (u(rng) < 0.001) {  // an inserted byte: after the delimiter it hits the next frame
        deliver(static_cast<std::uint8_t>(rng()));
        (is_delimiter ? insert_pending : body_touched) = true;
      }
    }
    if (!body_touched && delimiter_ok && previous_delimiter_intact) {
      ++ideal;
    }
    previous_delimiter_intact = delimiter_ok;
  }
  std::printf("sent %d, untouched %ld, accepted %ld, corrupt accepted %ld\n", kFrames, ideal,
              accepted, corrupt_accepted);
  EXPECT_EQ(corrupt_accepted, 0);
  EXPECT_GE(static_cast<double>(accepted), 0.95 * static_cast<double>(ideal));
  // A few hits are harmless (an inserted 0x00 beside a delimiter is just another
  // delimiter), so a correct decoder may deliver a handful more than the untouched count.
  EXPECT_LE(accepted, ideal + ideal / 1000);
}

}  // namespace
}  // namespace ddmr::protocol
