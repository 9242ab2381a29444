#ifndef DDMR_FIRMWARE_WT61_PARSER_HPP
#define DDMR_FIRMWARE_WT61_PARSER_HPP

// Parser for the SEN0386 (a WT61-family serial IMU): 11-byte packets 0x55, type, four
// little-endian int16 values, checksum = low byte of the sum of the first 10 bytes.
// 0x52: angular rate x, y, z (value / 32768 * 2000 deg/s); 0x53: roll, pitch, yaw
// (value / 32768 * 180 deg). Portable C++11, unit-tested on the host.

#include <stdint.h>

namespace ddmr {
namespace firmware {

class Wt61Parser {
 public:
  Wt61Parser()
      : length_(0),
        yaw_urad_(0),
        yaw_rate_urad_s_(0),
        packets_(0),
        bad_checksums_(0),
        fresh_angle_(false) {}

  /// Feed one byte. Returns true when it completed a valid angle packet.
  bool feed(uint8_t byte);

  int32_t yaw_urad() const { return yaw_urad_; }
  int32_t yaw_rate_urad_s() const { return yaw_rate_urad_s_; }
  uint32_t packets() const { return packets_; }
  uint32_t bad_checksums() const { return bad_checksums_; }

 private:
  uint8_t buffer_[11];
  uint8_t length_;
  int32_t yaw_urad_;
  int32_t yaw_rate_urad_s_;
  uint32_t packets_;
  uint32_t bad_checksums_;
  bool fresh_angle_;
};

}  // namespace firmware
}  // namespace ddmr

#endif
