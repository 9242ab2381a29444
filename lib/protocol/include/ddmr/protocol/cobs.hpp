#ifndef DDMR_PROTOCOL_COBS_HPP
#define DDMR_PROTOCOL_COBS_HPP

// Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999): the encoded data contains no
// zero byte, so 0x00 can delimit frames. Overhead: one byte per 254, plus one.

#include <stddef.h>
#include <stdint.h>

namespace ddmr {
namespace protocol {

/// Largest encoding of n bytes.
inline size_t cobs_max_encoded(size_t n) {
  return n + n / 254 + 1;
}

/// Encodes `len` bytes into `out` (no delimiter). Returns the encoded length, or 0 when
/// `out_cap` is too small. Real-time safe.
size_t cobs_encode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap);

/// Decodes `len` encoded bytes (without the delimiter) into `out`. Returns the decoded
/// length, or -1 for an invalid encoding (a zero byte, a code that runs past the end) or
/// when `out_cap` is too small. Real-time safe.
int cobs_decode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap);

}  // namespace protocol
}  // namespace ddmr

#endif
