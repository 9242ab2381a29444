#ifndef DDMR_FIRMWARE_IMU_HPP
#define DDMR_FIRMWARE_IMU_HPP

// The SEN0386 IMU on UART1: its bytes (uart.hpp's ring) through the WT61 parser. AVR only.

#include <stdint.h>

#include "wt61_parser.hpp"

namespace ddmr {
namespace firmware {

/// The last yaw and yaw rate, and the packet counts.
extern Wt61Parser g_imu;
/// millis() at the last valid angle packet (schedule.hpp's imu_fresh()).
extern uint32_t g_last_imu_ms;

/// Parses what UART1 received since the last call. From the main loop only.
void imu_poll();

}  // namespace firmware
}  // namespace ddmr

#endif
