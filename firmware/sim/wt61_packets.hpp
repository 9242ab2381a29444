// SPDX-License-Identifier: GPL-3.0-or-later (this folder links simavr; see README.md)
#ifndef DDMR_FIRMWARE_SIM_WT61_PACKETS_HPP
#define DDMR_FIRMWARE_SIM_WT61_PACKETS_HPP

// The SEN0386 (WT61 family) as the harness emulates it: 11-byte packets, 0x55, type, four
// little-endian int16, checksum = low byte of the sum of the first ten. 0x52 carries the
// angular rates (value / 32768 * 2000 deg/s), 0x53 roll, pitch, yaw (value / 32768 * 180 deg).

#include <array>
#include <cmath>
#include <cstdint>

namespace ddmr::firmware::sim {

using Wt61Packet = std::array<std::uint8_t, 11>;

inline Wt61Packet wt61_packet(std::uint8_t type, std::int16_t v0, std::int16_t v1, std::int16_t v2,
                              std::int16_t v3) {
  Wt61Packet p{};
  p[0] = 0x55;
  p[1] = type;
  const std::int16_t v[4] = {v0, v1, v2, v3};
  for (int i = 0; i < 4; ++i) {
    p[2 + 2 * i] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v[i]) & 0xff);
    p[3 + 2 * i] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(v[i]) >> 8);
  }
  std::uint8_t sum = 0;
  for (int i = 0; i < 10; ++i) {
    sum = static_cast<std::uint8_t>(sum + p[i]);
  }
  p[10] = sum;
  return p;
}

/// Yaw in (-pi, pi] as the sensor reports it (it wraps at +-180 deg).
inline Wt61Packet wt61_angle_packet(double yaw_rad) {
  const double wrapped = std::remainder(yaw_rad, 2.0 * M_PI);
  const double raw = std::round(wrapped / M_PI * 32768.0);
  const auto yaw = static_cast<std::int16_t>(std::fmax(-32768.0, std::fmin(32767.0, raw)));
  return wt61_packet(0x53, 0, 0, yaw, 2500 /* 25 C */);
}

inline Wt61Packet wt61_rate_packet(double yaw_rate_rad_s) {
  const double raw = std::round(yaw_rate_rad_s * 180.0 / M_PI / 2000.0 * 32768.0);
  const auto rate = static_cast<std::int16_t>(std::fmax(-32768.0, std::fmin(32767.0, raw)));
  return wt61_packet(0x52, 0, 0, rate, 2500);
}

}  // namespace ddmr::firmware::sim

#endif
