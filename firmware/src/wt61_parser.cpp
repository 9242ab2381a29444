#include "wt61_parser.hpp"

namespace ddmr {
namespace firmware {
namespace {

int16_t le16(const uint8_t* p) {
  return static_cast<int16_t>(p[0] | (p[1] << 8));
}

// The products need 64 bits: long is 32 bits on the AVR, and 32767 * 3141593 does not fit
// in 32 (the firmware-in-the-loop test found this; the host, with a 64-bit long, cannot).
// 180 deg / 32768 in micro-radians: pi / 32768 * 1e6 = 95.8738 urad per count.
int32_t angle_urad(int16_t raw) {
  return static_cast<int32_t>((static_cast<int64_t>(raw) * 3141593LL) / 32768LL);
}
// 2000 deg/s / 32768 in micro-radians per second: 1065.264 urad/s per count.
int32_t rate_urad_s(int16_t raw) {
  return static_cast<int32_t>((static_cast<int64_t>(raw) * 34906585LL) / 32768LL);
}

}  // namespace

bool Wt61Parser::feed(uint8_t byte) {
  if (length_ == 0 && byte != 0x55) {
    return false;  // hunt for the header
  }
  buffer_[length_++] = byte;
  if (length_ < 11) {
    return false;
  }
  length_ = 0;
  uint8_t sum = 0;
  for (uint8_t i = 0; i < 10; ++i) {
    sum = static_cast<uint8_t>(sum + buffer_[i]);
  }
  if (sum != buffer_[10]) {
    ++bad_checksums_;
    return false;
  }
  ++packets_;
  if (buffer_[1] == 0x52) {
    yaw_rate_urad_s_ = rate_urad_s(le16(buffer_ + 6));
  } else if (buffer_[1] == 0x53) {
    yaw_urad_ = angle_urad(le16(buffer_ + 6));
    return true;
  }
  return false;
}

}  // namespace firmware
}  // namespace ddmr
