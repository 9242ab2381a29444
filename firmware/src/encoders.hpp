#ifndef DDMR_FIRMWARE_ENCODERS_HPP
#define DDMR_FIRMWARE_ENCODERS_HPP

// The wheel encoders, x4 quadrature in the external interrupts: left on INT4/INT5 (PE4, PE5
// = pins 2, 3), right on INT0/INT1 (PD0, PD1 = pins 21, 20). The counters are the boot
// record's (boot.hpp): each edge updates the count that a reset keeps. AVR only.

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

#include "boot.hpp"
#include "quadrature.hpp"

namespace ddmr {
namespace firmware {

const uint32_t kCountsPerRev = 28000;  // 500 CPR x 4 edges x 14:1

/// Pins, pull-ups, and the A/B state from the pins; enables the four interrupts. After
/// boot_start().
void encoders_init();

/// A count as the interrupts leave it: four bytes, read with the interrupts held off.
inline int32_t read_count(const QuadratureCounter& q) {
  uint8_t s = SREG;
  cli();
  const int32_t c = q.count;
  SREG = s;
  return c;
}

inline int32_t left_count() {
  return read_count(g_record.left);
}
inline int32_t right_count() {
  return read_count(g_record.right);
}

}  // namespace firmware
}  // namespace ddmr

#endif
