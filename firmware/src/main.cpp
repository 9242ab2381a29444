// ddmr wheel-board firmware for the Arduino Mega 2560 (ATmega2560, 16 MHz).
// Registers are set up directly (no Arduino core): fast-PWM timers, INT0-INT7 encoder
// interrupts and interrupt-driven UARTs, so that simavr runs this exact image.
// Pins: firmware/README.md. Protocol: docs/protocol.md (lib/protocol, shared with the host).
// One driver per file: clock (Timer1), uart (UART0 host, UART1 IMU), encoders, motors, imu,
// link (the host's frames), boot (the record that survives a reset, boot_record.hpp).
// This file: the order of initialisation, the watchdog, and the scheduling loop
// (schedule.hpp): the wheel PI every 5 ms, a sensor report every 10 ms, a heartbeat each second.

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <stdint.h>

#include "boot.hpp"
#include "clock.hpp"
#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"
#include "encoders.hpp"
#include "imu.hpp"
#include "link.hpp"
#include "motors.hpp"
#include "schedule.hpp"
#include "uart.hpp"
#include "wheel_pi.hpp"

using namespace ddmr::protocol;
using namespace ddmr::firmware;

namespace {

const float kRadPerCount = 6.2831853f / kCountsPerRev;

WheelPi g_pi_left = {0.02f, 0.2f, 1.0f / 30.0f, 0.0f};
WheelPi g_pi_right = {0.02f, 0.2f, 1.0f / 30.0f, 0.0f};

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
  boot_start(reset_cause);
  clock_init();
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
  uint32_t next_heartbeat = millis() + kHeartbeatPeriodMs;
  int32_t last_left = left_count();
  int32_t last_right = right_count();
  float speed_left = 0.0f;
  float speed_right = 0.0f;
  for (;;) {
    // The only watchdog reset: a pass of the loop that hangs for 250 ms resets the board.
    wdt_reset();
    uint8_t b;
    while (g_host_rx.pop(&b)) {
      if (decoder.feed(b) == kDecodeFrame)
        handle_frame(decoder.frame());
    }
    imu_poll();
    const uint32_t now = millis();
    if (deadline_reached(now, next_control)) {
      next_control += kControlPeriodMs;
      const int32_t left = left_count();
      const int32_t right = right_count();
      const float dt = kControlPeriodMs * 0.001f;
      speed_left = static_cast<float>(left - last_left) * kRadPerCount / dt;
      speed_right = static_cast<float>(right - last_right) * kRadPerCount / dt;
      const bool turned = left != last_left || right != last_right;
      last_left = left;
      last_right = right;
      const uint16_t before = g_status;
      if (command_timed_out(g_have_command, now, g_last_command_ms)) {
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
      boot_record_set_motion(g_record, motors_driven() || turned);
      if (imu_fresh(now, g_last_imu_ms, g_imu.packets())) {
        g_status |= kStatImuValid;
      } else {
        g_status &= static_cast<uint16_t>(~kStatImuValid);
      }
      if (g_status != before)
        send_status();
    }
    if (deadline_reached(now, next_report)) {
      next_report += kReportPeriodMs;
      send_sensor_report();
    }
    if (deadline_reached(now, next_heartbeat)) {
      next_heartbeat += kHeartbeatPeriodMs;
      send_heartbeat(now);
    }
  }
}
