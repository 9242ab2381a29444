// Timers 3 and 4 as the motors' PWM, and the direction pins.

#include "motors.hpp"

#include <stdint.h>

namespace ddmr {
namespace firmware {

namespace {
const uint16_t kPwmTop = 799;  // 16 MHz / 800 = 20 kHz fast PWM
}  // namespace

void motors_init() {
  DDRE |= _BV(PE3);
  DDRH |= _BV(PH3);
  DDRA |= _BV(PA0) | _BV(PA1);
  TCCR3A = _BV(COM3A1) | _BV(WGM31);
  TCCR3B = _BV(WGM33) | _BV(WGM32) | _BV(CS30);
  ICR3 = kPwmTop;
  OCR3A = 0;
  TCCR4A = _BV(COM4A1) | _BV(WGM41);
  TCCR4B = _BV(WGM43) | _BV(WGM42) | _BV(CS40);
  ICR4 = kPwmTop;
  OCR4A = 0;
}

void set_motor(bool left, float duty) {
  const bool reverse = duty < 0.0f;
  const float magnitude = reverse ? -duty : duty;
  const uint16_t ocr = static_cast<uint16_t>(magnitude * kPwmTop + 0.5f);
  if (left) {
    if (reverse)
      PORTA |= _BV(PA0);
    else
      PORTA &= static_cast<uint8_t>(~_BV(PA0));
    OCR3A = ocr;
  } else {
    if (reverse)
      PORTA |= _BV(PA1);
    else
      PORTA &= static_cast<uint8_t>(~_BV(PA1));
    OCR4A = ocr;
  }
}

}  // namespace firmware
}  // namespace ddmr
