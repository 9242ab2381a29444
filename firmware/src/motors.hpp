#ifndef DDMR_FIRMWARE_MOTORS_HPP
#define DDMR_FIRMWARE_MOTORS_HPP

// The motor drivers: left PWM OC3A (PE3, pin 5), right PWM OC4A (PH3, pin 6); direction PA0
// (pin 22) and PA1 (pin 23), high = reverse. Fast PWM mode 14 (TOP = ICR), non-inverting,
// 20 kHz. AVR only.

#include <avr/io.h>

namespace ddmr {
namespace firmware {

/// Pins and timers, both outputs at 0.
void motors_init();

/// `duty` in [-1, 1] (the sign is the direction pin), rounded to the timer's 800 steps.
void set_motor(bool left, float duty);

/// A motor is driven: either PWM output non-zero, read from the registers set_motor() wrote.
inline bool motors_driven() {
  return OCR3A != 0 || OCR4A != 0;
}

}  // namespace firmware
}  // namespace ddmr

#endif
