// ddmr wheel-board firmware for the Arduino Mega 2560 (ATmega2560, 16 MHz).
// Registers are set up directly (no Arduino core): fast-PWM timers, INT0-INT7 encoder
// interrupts and interrupt-driven UARTs, so that simavr runs this exact image.
// Pins: firmware/README.md. Protocol: docs/protocol.md (lib/protocol, shared with the host).
// What survives a reset (counts, boot_id, count_epoch): boot_record.hpp.

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <stdint.h>

#include "boot_record.hpp"
#include "ddmr/protocol/crc32.hpp"
#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"
#include "quadrature.hpp"
#include "wheel_pi.hpp"
#include "wt61_parser.hpp"

extern "C" uint8_t __heap_start;  // the linker's end of .noinit: SRAM nobody has written

using namespace ddmr::protocol;
using namespace ddmr::firmware;

#ifndef DDMR_UART_BAUD
#define DDMR_UART_BAUD 115200UL
#endif

namespace {

const uint8_t kFirmwareMajor = 0;
const uint8_t kFirmwareMinor = 1;
const uint32_t kCountsPerRev = 28000;    // 500 CPR x 4 edges x 14:1
const uint16_t kReportPeriodMs = 10;     // 100 Hz sensor reports
const uint16_t kControlPeriodMs = 5;     // 200 Hz wheel PI
const uint16_t kCommandTimeoutMs = 200;  // no command: motors off
const uint16_t kPwmTop = 799;            // 16 MHz / 800 = 20 kHz fast PWM
const float kRadPerCount = 6.2831853f / kCountsPerRev;

// ---- time: Timer1 CTC at 1 kHz ----
volatile uint32_t g_ms = 0;
ISR(TIMER1_COMPA_vect) {
  ++g_ms;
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

// ---- UART0 (host) and UART1 (IMU): interrupt-driven rings ----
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
  uint8_t free_slots() const { return static_cast<uint8_t>((tail - head - 1) & kMask); }
};

Ring<128> g_rx0;
Ring<128> g_tx0;
Ring<64> g_rx1;

ISR(USART0_RX_vect) {
  g_rx0.push(UDR0);
}
ISR(USART1_RX_vect) {
  g_rx1.push(UDR1);
}
ISR(USART0_UDRE_vect) {
  uint8_t b;
  if (g_tx0.pop(&b)) {
    UDR0 = b;
  } else {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
  }
}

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

bool send_bytes(const uint8_t* p, uint8_t n) {
  // All or nothing: a frame that does not fit is dropped whole, never cut.
  uint8_t free_slots;
  {
    uint8_t s = SREG;
    cli();
    free_slots = g_tx0.free_slots();
    SREG = s;
  }
  if (free_slots < n)
    return false;
  for (uint8_t i = 0; i < n; ++i)
    g_tx0.push(p[i]);
  UCSR0B |= _BV(UDRIE0);
  return true;
}

// Frames sent since the last HELLO: every HELLO carries sequence 0 (protocol v2).
uint16_t g_tx_sequence = 0;
void send_message(uint8_t type, const uint8_t* payload, uint8_t length) {
  uint8_t wire[kMaxWireFrame];
  const uint8_t n =
      static_cast<uint8_t>(encode_frame(type, g_tx_sequence, payload, length, wire, sizeof wire));
  if (n > 0 && send_bytes(wire, n))
    ++g_tx_sequence;
}

// ---- the record that survives a reset (boot_record.hpp) ----
// In .noinit: neither the C runtime nor the Arduino Mega's stk500v2 bootloader writes it.
// That bootloader uses a few bytes at the start of SRAM (its globals, which are our .data)
// and its stack at the top; .noinit follows our .bss, in between. If it were ever
// overwritten, the check words fail and the counts restart in a new epoch: never wrong.
BootRecord g_record __attribute__((section(".noinit")));
BootOutcome g_boot;
QuadratureCounter& g_left = g_record.left;
QuadratureCounter& g_right = g_record.right;

/// Entropy for a power-on boot_id: SRAM powers up in a pattern that differs from chip to
/// chip and, in part, from one power-on to the next. 1 KiB past .noinit, below the stack.
uint32_t uninitialised_sram_crc() {
  return crc32(0, &__heap_start, 1024);
}

// ---- encoders: left on INT4/INT5 (PE4, PE5 = pins 2, 3), right on INT0/INT1 (PD0, PD1 =
// pins 21, 20). Every edge of A and B interrupts; the B vectors alias the A ones. The
// counters are the record's: each edge updates the count that a reset keeps.

// One read of the port: A and B from the same instant.
ISR(INT4_vect) {
  const uint8_t pins = PINE;
  quadrature_step(g_left, pins & _BV(PE4), pins & _BV(PE5));
}
ISR(INT5_vect, ISR_ALIASOF(INT4_vect));
ISR(INT0_vect) {
  const uint8_t pins = PIND;
  quadrature_step(g_right, pins & _BV(PD0), pins & _BV(PD1));
}
ISR(INT1_vect, ISR_ALIASOF(INT0_vect));

int32_t read_count(QuadratureCounter& q) {
  uint8_t s = SREG;
  cli();
  const int32_t c = q.count;
  SREG = s;
  return c;
}

void encoders_init() {
  DDRE &= static_cast<uint8_t>(~(_BV(PE4) | _BV(PE5)));
  DDRD &= static_cast<uint8_t>(~(_BV(PD0) | _BV(PD1)));
  PORTE |= _BV(PE4) | _BV(PE5);  // pull-ups for open-collector encoders
  PORTD |= _BV(PD0) | _BV(PD1);
  // The A/B state from the pins, not the record: edges while the board was down are lost
  // (MovingAtReset says so), and must not turn into a step at the first edge.
  g_left.state = static_cast<uint8_t>(((PINE & _BV(PE4)) ? 2 : 0) | ((PINE & _BV(PE5)) ? 1 : 0));
  g_right.state = static_cast<uint8_t>(((PIND & _BV(PD0)) ? 2 : 0) | ((PIND & _BV(PD1)) ? 1 : 0));
  EICRA = _BV(ISC00) | _BV(ISC10);  // INT0, INT1: any edge
  EICRB = _BV(ISC40) | _BV(ISC50);  // INT4, INT5: any edge
  EIMSK = _BV(INT0) | _BV(INT1) | _BV(INT4) | _BV(INT5);
}

// ---- motors: left PWM OC3A (PE3, pin 5), right PWM OC4A (PH3, pin 6); direction PA0
// (pin 22) and PA1 (pin 23). Fast PWM mode 14 (TOP = ICR), non-inverting, 20 kHz.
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

void timer1_init() {
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11) | _BV(CS10);  // CTC, prescaler 64
  OCR1A = 249;                                  // 16 MHz / 64 / 250 = 1 kHz
  TIMSK1 = _BV(OCIE1A);
}

// ---- state ----
float g_target_left = 0.0f;
float g_target_right = 0.0f;
uint16_t g_last_command_seq = 0;
uint32_t g_last_command_ms = 0;
bool g_have_command = false;
uint16_t g_status = 0;
uint8_t g_fault = kFaultNone;
Wt61Parser g_imu;
uint32_t g_last_imu_ms = 0;
WheelPi g_pi_left = {0.02f, 0.2f, 1.0f / 30.0f, 0.0f};
WheelPi g_pi_right = {0.02f, 0.2f, 1.0f / 30.0f, 0.0f};

void send_hello() {
  HelloMsg h;
  h.protocol_version = kProtocolVersion;
  h.firmware_major = kFirmwareMajor;
  h.firmware_minor = kFirmwareMinor;
  h.counts_per_rev = kCountsPerRev;
  h.capabilities = kCapImu | kCapCommandWatchdog | kCapHardwareWatchdog;
  h.report_rate_hz = 1000 / kReportPeriodMs;
  h.boot_id = g_boot.boot_id;
  h.count_epoch = g_boot.count_epoch;
  h.reset_cause = g_boot.reset_cause;
  h.flags = g_boot.flags;
  uint8_t p[kHelloBytes];
  send_message(kMsgHello, p, pack_hello(h, p));
}

void send_status() {
  StatusMsg m;
  m.fault_code = g_fault;
  m.status = g_status;
  m.detail = 0;
  uint8_t p[kStatusBytes];
  send_message(kMsgStatus, p, pack_status(m, p));
}

void handle_frame(const Frame& f) {
  if (f.version != kProtocolVersion)
    return;
  if (f.type == kMsgHelloRequest) {
    send_hello();
  } else if (f.type == kMsgWheelCommand) {
    WheelCommandMsg c;
    if (unpack_wheel_command(f.payload, f.length, &c)) {
      g_target_left = static_cast<float>(c.left_mrad_s) * 0.001f;
      g_target_right = static_cast<float>(c.right_mrad_s) * 0.001f;
      g_last_command_seq = f.sequence;
      g_last_command_ms = millis();
      g_have_command = true;
    }
  }
}

}  // namespace

int main() {
  // MCUSR as the reset left it, cleared for the next one. The Arduino Mega's stock stk500v2
  // bootloader reads and clears MCUSR itself and does not pass it on, so behind it this
  // reads 0 ("not known"): then the record's check words alone tell a power loss (noise)
  // from a reset that kept SRAM. Without a bootloader (ISP flashing) the bits are real.
  const uint8_t reset_cause = MCUSR;
  MCUSR = 0;
  wdt_disable();
  // Interrupts are still off: no encoder edge can change the counters under this.
  g_boot = boot_record_start(g_record, reset_cause, uninitialised_sram_crc());
  timer1_init();
  uart_init();
  encoders_init();
  motors_init();
  sei();
  wdt_enable(WDTO_250MS);
  if (reset_cause & _BV(WDRF)) {
    g_fault = kFaultWatchdogReset;
  }
  send_hello();
  if (g_fault != kFaultNone)
    send_status();

  FrameDecoder decoder;
  uint32_t next_control = millis() + kControlPeriodMs;
  uint32_t next_report = millis() + kReportPeriodMs;
  uint32_t next_heartbeat = millis() + 1000;
  int32_t last_left = read_count(g_left);
  int32_t last_right = read_count(g_right);
  float speed_left = 0.0f;
  float speed_right = 0.0f;
  for (;;) {
    wdt_reset();
    uint8_t b;
    while (g_rx0.pop(&b)) {
      if (decoder.feed(b) == kDecodeFrame)
        handle_frame(decoder.frame());
    }
    while (g_rx1.pop(&b)) {
      if (g_imu.feed(b))
        g_last_imu_ms = millis();
    }
    const uint32_t now = millis();
    if (static_cast<int32_t>(now - next_control) >= 0) {
      next_control += kControlPeriodMs;
      const int32_t left = read_count(g_left);
      const int32_t right = read_count(g_right);
      const float dt = kControlPeriodMs * 0.001f;
      speed_left = static_cast<float>(left - last_left) * kRadPerCount / dt;
      speed_right = static_cast<float>(right - last_right) * kRadPerCount / dt;
      const bool turned = left != last_left || right != last_right;
      last_left = left;
      last_right = right;
      const bool timed_out = !g_have_command || now - g_last_command_ms > kCommandTimeoutMs;
      const uint16_t before = g_status;
      if (timed_out) {
        g_status |= kStatCommandTimeout;
        g_pi_left.reset();
        g_pi_right.reset();
        set_motor(true, 0.0f);
        set_motor(false, 0.0f);
        if (g_have_command)
          g_fault = kFaultCommandTimeout;
      } else {
        g_status &= static_cast<uint16_t>(~kStatCommandTimeout);
        if (g_fault == kFaultCommandTimeout)
          g_fault = kFaultNone;
        set_motor(true, g_pi_left.update(g_target_left, speed_left, dt));
        set_motor(false, g_pi_right.update(g_target_right, speed_right, dt));
      }
      // What a reset right now would have missed: PWM on, or a wheel turning (one count
      // in 5 ms is 0.045 rad/s). Read from the registers just written.
      const bool driven = OCR3A != 0 || OCR4A != 0;
      boot_record_set_motion(g_record, driven || turned);
      if (now - g_last_imu_ms < 100 && g_imu.packets() > 0) {
        g_status |= kStatImuValid;
      } else {
        g_status &= static_cast<uint16_t>(~kStatImuValid);
      }
      if (g_status != before)
        send_status();
    }
    if (static_cast<int32_t>(now - next_report) >= 0) {
      next_report += kReportPeriodMs;
      SensorReportMsg r;
      r.mcu_time_us = micros();
      r.left_counts = read_count(g_left);
      r.right_counts = read_count(g_right);
      r.imu_yaw_urad = g_imu.yaw_urad();
      r.imu_yaw_rate_urad_s = g_imu.yaw_rate_urad_s();
      r.status = g_status;
      r.last_command_seq = g_last_command_seq;
      r.boot_tag = static_cast<uint16_t>(g_boot.boot_id);
      uint8_t p[kSensorReportBytes];
      send_message(kMsgSensorReport, p, pack_sensor_report(r, p));
    }
    if (static_cast<int32_t>(now - next_heartbeat) >= 0) {
      next_heartbeat += 1000;
      HeartbeatMsg h;
      h.uptime_ms = now;
      uint8_t p[kHeartbeatBytes];
      send_message(kMsgHeartbeat, p, pack_heartbeat(h, p));
    }
  }
}
