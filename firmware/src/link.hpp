#ifndef DDMR_FIRMWARE_LINK_HPP
#define DDMR_FIRMWARE_LINK_HPP

// The host link (docs/protocol.md, lib/protocol): the frames the board sends, and what the
// frames it receives set. Every frame sent is numbered from 0 at boot. AVR only.

#include <stdint.h>

#include "ddmr/protocol/frame.hpp"

namespace ddmr {
namespace firmware {

/// The last valid WHEEL_COMMAND: wheel speed targets (rad/s), its sequence number, and
/// millis() when it arrived. g_have_command stays false until the first one.
extern float g_target_left;
extern float g_target_right;
extern uint16_t g_last_command_seq;
extern uint32_t g_last_command_ms;
extern bool g_have_command;

/// What STATUS and SENSOR_REPORT say: protocol::StatusBit bits, and one protocol::FaultCode.
/// Set by the main loop, which sends STATUS when they change.
extern uint16_t g_status;
extern uint8_t g_fault;

/// A decoded frame from the host: HELLO_REQUEST answers HELLO; WHEEL_COMMAND sets the
/// command above. Frames of another protocol version, and other types, are ignored.
void handle_frame(const protocol::Frame& f);

/// HELLO: protocol and firmware versions, capabilities, report rate, and g_boot's boot_id,
/// count_epoch, reset cause and flags.
void send_hello();
/// STATUS: g_fault and g_status.
void send_status();
/// SENSOR_REPORT: micros(), both counts, the IMU, g_status, the last command's sequence and
/// the boot tag (low 16 bits of boot_id).
void send_sensor_report();
/// HEARTBEAT with the uptime `now_ms`.
void send_heartbeat(uint32_t now_ms);

}  // namespace firmware
}  // namespace ddmr

#endif
