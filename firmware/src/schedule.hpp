#ifndef DDMR_FIRMWARE_SCHEDULE_HPP
#define DDMR_FIRMWARE_SCHEDULE_HPP

// The main loop's timing rules (main.cpp): its periods, the deadline test, and the command
// watchdog and IMU freshness rules. All times are millis(), which wraps every 49.7 days:
// every rule compares differences, never absolute times, so that the wrap is invisible.
// Portable C++11, unit-tested on the host (tests/firmware/schedule_test.cpp).

#include <stdint.h>

namespace ddmr {
namespace firmware {

const uint16_t kControlPeriodMs = 5;       // 200 Hz wheel PI
const uint16_t kReportPeriodMs = 10;       // 100 Hz sensor reports (HELLO announces the rate)
const uint16_t kHeartbeatPeriodMs = 1000;  // HEARTBEAT each second
const uint16_t kCommandTimeoutMs = 200;    // no command: motors off
const uint16_t kImuTimeoutMs = 100;        // no IMU packet: the IMU-valid status bit clears

/// True once `now` is at or past `deadline`, across the wrap: deadlines are at most 2^31 ms
/// (24.8 days) ahead. The loop then advances the deadline by its period (not to now + period),
/// so that a late pass does not shift the phase of the next ones.
inline bool deadline_reached(uint32_t now, uint32_t deadline) {
  return static_cast<int32_t>(now - deadline) >= 0;
}

/// The command watchdog: the motors are off before the first WHEEL_COMMAND, and when the last
/// one is more than kCommandTimeoutMs old (exactly kCommandTimeoutMs still drives them).
inline bool command_timed_out(bool have_command, uint32_t now, uint32_t last_command_ms) {
  return !have_command || now - last_command_ms > kCommandTimeoutMs;
}

/// The IMU-valid status bit: at least one packet ever, and the last within kImuTimeoutMs.
inline bool imu_fresh(uint32_t now, uint32_t last_packet_ms, uint32_t packets) {
  return now - last_packet_ms < kImuTimeoutMs && packets > 0;
}

}  // namespace firmware
}  // namespace ddmr

#endif
