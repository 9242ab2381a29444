// The encoder interrupts. Every edge of A and B interrupts; the B vectors alias the A ones
// (no ISR calls another). Their length is the latency the other wheel's edges see: the
// quadrature step is inlined (quadrature.hpp), and the counters are addressed directly
// (g_record's fields, link-time constants; a reference to them would cost a load).

#include "encoders.hpp"

using ddmr::firmware::g_record;
using ddmr::firmware::quadrature_step;

// One read of the port: A and B from the same instant.
ISR(INT4_vect) {
  const uint8_t pins = PINE;
  quadrature_step(g_record.left, pins & _BV(PE4), pins & _BV(PE5));
}
ISR(INT5_vect, ISR_ALIASOF(INT4_vect));
ISR(INT0_vect) {
  const uint8_t pins = PIND;
  quadrature_step(g_record.right, pins & _BV(PD0), pins & _BV(PD1));
}
ISR(INT1_vect, ISR_ALIASOF(INT0_vect));

namespace ddmr {
namespace firmware {

void encoders_init() {
  DDRE &= static_cast<uint8_t>(~(_BV(PE4) | _BV(PE5)));
  DDRD &= static_cast<uint8_t>(~(_BV(PD0) | _BV(PD1)));
  PORTE |= _BV(PE4) | _BV(PE5);  // pull-ups for open-collector encoders
  PORTD |= _BV(PD0) | _BV(PD1);
  // The A/B state from the pins, not the record: edges while the board was down are lost
  // (MovingAtReset says so), and must not turn into a step at the first edge.
  g_record.left.state =
      static_cast<uint8_t>(((PINE & _BV(PE4)) ? 2 : 0) | ((PINE & _BV(PE5)) ? 1 : 0));
  g_record.right.state =
      static_cast<uint8_t>(((PIND & _BV(PD0)) ? 2 : 0) | ((PIND & _BV(PD1)) ? 1 : 0));
  EICRA = _BV(ISC00) | _BV(ISC10);  // INT0, INT1: any edge
  EICRB = _BV(ISC40) | _BV(ISC50);  // INT4, INT5: any edge
  EIMSK = _BV(INT0) | _BV(INT1) | _BV(INT4) | _BV(INT5);
}

}  // namespace firmware
}  // namespace ddmr
