#include "ddmr/protocol/cobs.hpp"

namespace ddmr {
namespace protocol {

size_t cobs_encode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap) {
  if (out_cap < cobs_max_encoded(len)) {
    return 0;
  }
  size_t code_at = 0;
  size_t w = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < len; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = w++;
      code = 1;
    } else {
      out[w++] = in[i];
      if (++code == 0xFF) {
        out[code_at] = code;
        code_at = w++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return w;
}

int cobs_decode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap) {
  size_t r = 0;
  size_t w = 0;
  while (r < len) {
    const uint8_t code = in[r++];
    if (code == 0 || r + code - 1 > len) {
      return -1;
    }
    for (uint8_t i = 1; i < code; ++i) {
      if (in[r] == 0 || w >= out_cap) {
        return -1;
      }
      out[w++] = in[r++];
    }
    if (code != 0xFF && r < len) {
      if (w >= out_cap) {
        return -1;
      }
      out[w++] = 0;
    }
  }
  return static_cast<int>(w);
}

}  // namespace protocol
}  // namespace ddmr
