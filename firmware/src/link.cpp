// Framing and the messages the board sends. A frame that does not fit the transmit ring is
// dropped whole (host_send()), and does not take a sequence number: the host counts gaps in
// the sequence as frames lost on the wire, not in the board.

#include "link.hpp"

#include "boot.hpp"
#include "clock.hpp"
#include "ddmr/protocol/messages.hpp"
#include "encoders.hpp"
#include "imu.hpp"
#include "schedule.hpp"
#include "uart.hpp"

namespace ddmr {
namespace firmware {

using namespace ddmr::protocol;

float g_target_left = 0.0f;
float g_target_right = 0.0f;
uint16_t g_last_command_seq = 0;
uint32_t g_last_command_ms = 0;
bool g_have_command = false;
uint16_t g_status = 0;
uint8_t g_fault = kFaultNone;

namespace {

const uint8_t kFirmwareMajor = 0;
const uint8_t kFirmwareMinor = 1;

// Frames sent since boot (docs/protocol.md, "Sequence numbers"): the boot's HELLO is 0, and
// nothing resets it, HELLOs answering HELLO_REQUEST included.
uint16_t g_tx_sequence = 0;

void send_message(uint8_t type, const uint8_t* payload, uint8_t length) {
  uint8_t wire[kMaxWireFrame];
  const uint8_t n =
      static_cast<uint8_t>(encode_frame(type, g_tx_sequence, payload, length, wire, sizeof wire));
  if (n > 0 && host_send(wire, n))
    ++g_tx_sequence;
}

}  // namespace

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

void send_sensor_report() {
  SensorReportMsg r;
  r.mcu_time_us = micros();
  r.left_counts = left_count();
  r.right_counts = right_count();
  r.imu_yaw_urad = g_imu.yaw_urad();
  r.imu_yaw_rate_urad_s = g_imu.yaw_rate_urad_s();
  r.status = g_status;
  r.last_command_seq = g_last_command_seq;
  r.boot_tag = static_cast<uint16_t>(g_boot.boot_id);
  uint8_t p[kSensorReportBytes];
  send_message(kMsgSensorReport, p, pack_sensor_report(r, p));
}

void send_heartbeat(uint32_t now_ms) {
  HeartbeatMsg h;
  h.uptime_ms = now_ms;
  uint8_t p[kHeartbeatBytes];
  send_message(kMsgHeartbeat, p, pack_heartbeat(h, p));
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

}  // namespace firmware
}  // namespace ddmr
