// Timer1 as the clock: CTC at 1 kHz, prescaler 64 (4 us per tick).

#include "clock.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

namespace {
volatile uint32_t g_ms = 0;
}  // namespace

ISR(TIMER1_COMPA_vect) {
  ++g_ms;
}

namespace ddmr {
namespace firmware {

void clock_init() {
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11) | _BV(CS10);  // CTC, prescaler 64
  OCR1A = 249;                                  // 16 MHz / 64 / 250 = 1 kHz
  TIMSK1 = _BV(OCIE1A);
}

uint32_t millis() {
  uint8_t s = SREG;
  cli();
  const uint32_t ms = g_ms;
  SREG = s;
  return ms;
}

uint32_t micros() {
  uint8_t s = SREG;
  cli();
  uint32_t ms = g_ms;
  uint16_t t = TCNT1;
  if ((TIFR1 & _BV(OCF1A)) && t < 125) {
    ++ms;  // the compare fired but its ISR has not run yet
  }
  SREG = s;
  return ms * 1000UL + t * 4UL;  // prescaler 64: 4 us per tick
}

}  // namespace firmware
}  // namespace ddmr
