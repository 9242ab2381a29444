#ifndef DDMR_PROTOCOL_CRC32_HPP
#define DDMR_PROTOCOL_CRC32_HPP

// CRC-32/ISO-HDLC (Ethernet, zlib). Shared by the host (g++) and the firmware (avr-gcc 5.4):
// C-compatible C++11, no heap, no exceptions.

#include <stddef.h>
#include <stdint.h>

namespace ddmr {
namespace protocol {

/// CRC of `len` bytes; pass the previous result as `crc` to continue (start with 0).
/// Check value: crc32(0, "123456789", 9) == 0xCBF43926. Real-time safe.
uint32_t crc32(uint32_t crc, const uint8_t* data, size_t len);

}  // namespace protocol
}  // namespace ddmr

#endif
