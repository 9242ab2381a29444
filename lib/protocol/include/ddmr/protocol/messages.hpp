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

/// Why the board last started: the AVR's MCUSR bits, as the firmware read them at boot.
enum ResetCause {
  kResetPowerOn = 1u << 0,   ///< PORF: power was lost, so SRAM (and the counts) too
  kResetExternal = 1u << 1,  ///< EXTRF: the reset pin (DTR when the host opens the port)
  kResetBrownOut = 1u << 2,  ///< BORF: the supply sagged; SRAM is not trusted
  kResetWatchdog = 1u << 3,  ///< WDRF: the main loop hung for 250 ms
};

/// HELLO flags.
enum HelloFlag {
  /// The encoder counts continue those of the previous boot (the firmware's .noinit record
  /// held its check word), so a host may take count deltas across the reset.
  kHelloCountsKept = 1u << 0,
  /// At the last control period before the reset the motors were driven or a wheel was
  /// turning: edges were missed while the board was down, so the counts are not exact.
  kHelloMovingAtReset = 1u << 1,
};

/// The board's identity and the state of its counts (docs/protocol.md, "HELLO"). A host
/// reads byte 0 (the protocol version) of any HELLO first; a HELLO of its own version is at
/// least kHelloBytes long, and bytes past those are a newer firmware's additions, ignored.
struct HelloMsg {
  uint8_t protocol_version;
  uint8_t firmware_major;
  uint8_t firmware_minor;
  uint32_t counts_per_rev;
  uint16_t capabilities;
  uint16_t report_rate_hz;
  /// Different at every start of the firmware (any reset or power-on).
  uint32_t boot_id;
  /// Names one unbroken series of encoder counts: kept across a reset while the counts are
  /// exact, a new value when they restarted (power-on) or missed motion (moving at reset).
  uint32_t count_epoch;
  uint8_t reset_cause;  ///< ResetCause bits
  uint8_t flags;        ///< HelloFlag bits
};
const uint8_t kHelloBytes = 21;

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
  uint16_t last_command_seq;  ///< frame sequence of the last WHEEL_COMMAND applied
  uint16_t boot_tag;          ///< the low 16 bits of this boot's HELLO boot_id
};
const uint8_t kSensorReportBytes = 26;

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
/// length. unpack_*: false when `length` is not the message's size (for HELLO: shorter than
/// kHelloBytes, or of another protocol version; see hello_version()).
uint8_t pack_hello(const HelloMsg& m, uint8_t* out);
bool unpack_hello(const uint8_t* p, uint8_t length, HelloMsg* m);
/// The protocol version a HELLO of any version announces (its first byte); 0 if empty.
uint8_t hello_version(const uint8_t* p, uint8_t length);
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
