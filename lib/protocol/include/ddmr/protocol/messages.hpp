#ifndef DDMR_PROTOCOL_MESSAGES_HPP
#define DDMR_PROTOCOL_MESSAGES_HPP

// The messages of docs/protocol.md and their little-endian payloads. Shared by host and
// firmware: plain structs, explicit byte packing (no struct memcpy: no padding or
// endianness assumptions).

#include <stdint.h>

namespace ddmr {
namespace protocol {

enum MessageType {
  kMsgHello = 0x01,
  kMsgHelloRequest = 0x02,
  kMsgWheelCommand = 0x10,
  kMsgSensorReport = 0x20,
  kMsgHeartbeat = 0x30,
  kMsgStatus = 0x40,
};

enum Capability {
  kCapImu = 1u << 0,
  kCapCommandWatchdog = 1u << 1,
  kCapHardwareWatchdog = 1u << 2
};
enum StatusBit {
  kStatImuValid = 1u << 0,
  kStatCommandTimeout = 1u << 1,
  kStatMotorFault = 1u << 2
};
enum FaultCode {
  kFaultNone = 0,
  kFaultCommandTimeout = 1,
  kFaultImuLost = 2,
  kFaultWatchdogReset = 3
};

struct HelloMsg {
  uint8_t protocol_version;
  uint8_t firmware_major;
  uint8_t firmware_minor;
  uint32_t counts_per_rev;
  uint16_t capabilities;
  uint16_t report_rate_hz;
};
const uint8_t kHelloBytes = 11;

struct WheelCommandMsg {
  int32_t left_mrad_s;
  int32_t right_mrad_s;
};
const uint8_t kWheelCommandBytes = 8;

struct SensorReportMsg {
  uint32_t mcu_time_us;
  int32_t left_counts;
  int32_t right_counts;
  int32_t imu_yaw_urad;
  int32_t imu_yaw_rate_urad_s;
  uint16_t status;
  uint16_t last_command_seq;
};
const uint8_t kSensorReportBytes = 24;

struct HeartbeatMsg {
  uint32_t uptime_ms;
};
const uint8_t kHeartbeatBytes = 4;

struct StatusMsg {
  uint8_t fault_code;
  uint16_t status;
  uint16_t detail;
};
const uint8_t kStatusBytes = 5;

/// pack_*: writes the payload into `out` (at least the message's size) and returns its
/// length. unpack_*: false when `length` is not the message's size.
uint8_t pack_hello(const HelloMsg& m, uint8_t* out);
bool unpack_hello(const uint8_t* p, uint8_t length, HelloMsg* m);
uint8_t pack_wheel_command(const WheelCommandMsg& m, uint8_t* out);
bool unpack_wheel_command(const uint8_t* p, uint8_t length, WheelCommandMsg* m);
uint8_t pack_sensor_report(const SensorReportMsg& m, uint8_t* out);
bool unpack_sensor_report(const uint8_t* p, uint8_t length, SensorReportMsg* m);
uint8_t pack_heartbeat(const HeartbeatMsg& m, uint8_t* out);
bool unpack_heartbeat(const uint8_t* p, uint8_t length, HeartbeatMsg* m);
uint8_t pack_status(const StatusMsg& m, uint8_t* out);
bool unpack_status(const uint8_t* p, uint8_t length, StatusMsg* m);

}  // namespace protocol
}  // namespace ddmr

#endif
