#ifndef DDMR_FIRMWARE_CLOCK_HPP
#define DDMR_FIRMWARE_CLOCK_HPP

// Time since boot from Timer1 (CTC, 1 kHz compare interrupt). AVR only.

#include <stdint.h>

namespace ddmr {
namespace firmware {

/// Starts Timer1; the millisecond count runs once interrupts are enabled.
void clock_init();
/// Milliseconds since clock_init(); wraps every 49.7 days (schedule.hpp copes).
uint32_t millis();
/// Microseconds since clock_init(), 4 us resolution; wraps every 71.6 minutes.
uint32_t micros();

}  // namespace firmware
}  // namespace ddmr

#endif
