#ifndef DDMR_FIRMWARE_RING_HPP
#define DDMR_FIRMWARE_RING_HPP

// The UARTs' byte rings (uart.hpp): one writer and one reader, one of them an interrupt.
// The indices are single bytes, so that each side reads the other's index atomically on the
// AVR without holding interrupts off. Holds N - 1 bytes. Portable C++11, unit-tested on the
// host (tests/firmware/ring_test.cpp).

#include <stdint.h>

namespace ddmr {
namespace firmware {

// Power-of-two sizes: the index wrap is a mask. A `% 200` compiled to a 200-cycle division
// inside the UDRE interrupt, which delayed the encoder interrupts past the next edge at
// ~30 000 counts/s (found by the firmware-in-the-loop test, docs/firmware-in-the-loop.md).
template <uint8_t N>
struct Ring {
  static_assert((N & (N - 1)) == 0 && N >= 2, "a power of two");
  static const uint8_t kMask = N - 1;
  volatile uint8_t data[N];
  volatile uint8_t head;
  volatile uint8_t tail;
  /// False (and the byte dropped) when full.
  bool push(uint8_t b) {
    const uint8_t next = static_cast<uint8_t>((head + 1) & kMask);
    if (next == tail)
      return false;
    data[head] = b;
    head = next;
    return true;
  }
  bool pop(uint8_t* b) {
    if (head == tail)
      return false;
    *b = data[tail];
    tail = static_cast<uint8_t>((tail + 1) & kMask);
    return true;
  }
  /// Reads both indices: the caller holds off the other side's interrupt while it asks.
  uint8_t free_slots() const { return static_cast<uint8_t>((tail - head - 1) & kMask); }
};

}  // namespace firmware
}  // namespace ddmr

#endif
