#ifndef DDMR_FIRMWARE_QUADRATURE_HPP
#define DDMR_FIRMWARE_QUADRATURE_HPP

// x4 quadrature decoding: every edge of A and B counts. The step from the previous (A, B)
// state to the new one is +1, -1, or 0 (no change, or an impossible double step, which is
// ignored rather than guessed). Portable C++11; the ISRs call step() with the pin levels.

#include <stdint.h>

namespace ddmr {
namespace firmware {

/// Index: (previous state << 2) | new state, state = (A << 1) | B. Forward is the Gray
/// sequence 00 -> 10 -> 11 -> 01 -> 00 (A leads B).
const int8_t kQuadratureStep[16] = {0, -1, +1, 0, +1, 0, 0, -1, -1, 0, 0, +1, 0, +1, -1, 0};

/// Lives in the firmware's .noinit record (boot_record.hpp), so that a reset keeps it.
struct QuadratureCounter {
  volatile int32_t count;
  /// ~count, written right after it: a reset keeps the count only if the two still agree
  /// (random SRAM after a power loss, or a reset between the two stores, does not).
  volatile uint32_t count_inverse;
  uint8_t state;
};

#if defined(__GNUC__)
#define DDMR_ALWAYS_INLINE __attribute__((always_inline))
#else
#define DDMR_ALWAYS_INLINE
#endif

inline void quadrature_set(QuadratureCounter& q, int32_t count) {
  q.count = count;
  q.count_inverse = ~static_cast<uint32_t>(count);
}

inline bool quadrature_valid(const QuadratureCounter& q) {
  return q.count_inverse == ~static_cast<uint32_t>(q.count);
}

/// Inlined into the encoder interrupts: a call would make them save every call-clobbered
/// register, and their length is the latency the other wheel's edges see.
inline DDMR_ALWAYS_INLINE void quadrature_step(QuadratureCounter& q, uint8_t a, uint8_t b) {
  const uint8_t next = static_cast<uint8_t>((a ? 2 : 0) | (b ? 1 : 0));
  const int32_t count = q.count + kQuadratureStep[(q.state << 2) | next];
  q.count = count;
  q.count_inverse = ~static_cast<uint32_t>(count);
  q.state = next;
}

}  // namespace firmware
}  // namespace ddmr

#endif
