// The UARTs' registers and interrupts. The interrupts only move a byte between a data
// register and a ring: they delay the encoder interrupts (encoders.cpp) by their length.

#include "uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#ifndef DDMR_UART_BAUD
#define DDMR_UART_BAUD 115200UL
#endif

namespace ddmr {
namespace firmware {

Ring<128> g_host_rx;
Ring<64> g_imu_rx;

namespace {
Ring<128> g_host_tx;
}  // namespace

void uart_init() {
  // U2X: 16 MHz / (8 * 115200) - 1 = 16 (2.1 % error, as the Arduino core); 1 Mbit/s: 1.
  const uint16_t ubrr0 = static_cast<uint16_t>(F_CPU / (8UL * DDMR_UART_BAUD) - 1);
  UBRR0 = ubrr0;
  UCSR0A = _BV(U2X0);
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UBRR1 = static_cast<uint16_t>(F_CPU / (8UL * 115200UL) - 1);  // the IMU at 115200
  UCSR1A = _BV(U2X1);
  UCSR1B = _BV(RXEN1) | _BV(RXCIE1);
  UCSR1C = _BV(UCSZ11) | _BV(UCSZ10);
}

bool host_send(const uint8_t* p, uint8_t n) {
  uint8_t free_slots;
  {
    uint8_t s = SREG;
    cli();  // the UDRE interrupt moves the tail
    free_slots = g_host_tx.free_slots();
    SREG = s;
  }
  if (free_slots < n)
    return false;
  for (uint8_t i = 0; i < n; ++i)
    g_host_tx.push(p[i]);
  UCSR0B |= _BV(UDRIE0);
  return true;
}

}  // namespace firmware
}  // namespace ddmr

using ddmr::firmware::g_host_rx;
using ddmr::firmware::g_host_tx;
using ddmr::firmware::g_imu_rx;

ISR(USART0_RX_vect) {
  g_host_rx.push(UDR0);
}
ISR(USART1_RX_vect) {
  g_imu_rx.push(UDR1);
}
ISR(USART0_UDRE_vect) {
  uint8_t b;
  if (g_host_tx.pop(&b)) {
    UDR0 = b;
  } else {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));  // empty: off until host_send() queues more
  }
}
