#ifndef DDMR_FIRMWARE_UART_HPP
#define DDMR_FIRMWARE_UART_HPP

// UART0 (the host, DDMR_UART_BAUD) and UART1 (the IMU, receive only, 115 200 baud), both
// interrupt-driven through rings (ring.hpp). AVR only.

#include <stdint.h>

#include "ring.hpp"

namespace ddmr {
namespace firmware {

/// Filled by the receive interrupts, drained by the main loop. A byte that finds its ring
/// full is dropped (the frame's CRC then fails, or the IMU packet's checksum).
extern Ring<128> g_host_rx;
extern Ring<64> g_imu_rx;

void uart_init();

/// Queues `n` bytes for the host, all or nothing: a frame that does not fit is dropped whole,
/// never cut. False when dropped.
bool host_send(const uint8_t* p, uint8_t n);

}  // namespace firmware
}  // namespace ddmr

#endif
