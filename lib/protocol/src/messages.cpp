#include "ddmr/protocol/messages.hpp"

#include "ddmr/protocol/frame.hpp"

namespace ddmr {
namespace protocol {

uint8_t pack_hello(const HelloMsg& m, uint8_t* out) {
  out[0] = m.protocol_version;
  out[1] = m.firmware_major;
  out[2] = m.firmware_minor;
  put_u32(out + 3, m.counts_per_rev);
  put_u16(out + 7, m.capabilities);
  put_u16(out + 9, m.report_rate_hz);
  put_u32(out + 11, m.boot_id);
  put_u32(out + 15, m.count_epoch);
  out[19] = m.reset_cause;
  out[20] = m.flags;
  return kHelloBytes;
}

uint8_t hello_version(const uint8_t* p, uint8_t length) {
  return length > 0 ? p[0] : 0;
}

bool unpack_hello(const uint8_t* p, uint8_t length, HelloMsg* m) {
  if (length < kHelloBytes || p[0] != kProtocolVersion) {
    return false;
  }
  m->protocol_version = p[0];
  m->firmware_major = p[1];
  m->firmware_minor = p[2];
  m->counts_per_rev = get_u32(p + 3);
  m->capabilities = get_u16(p + 7);
  m->report_rate_hz = get_u16(p + 9);
  m->boot_id = get_u32(p + 11);
  m->count_epoch = get_u32(p + 15);
  m->reset_cause = p[19];
  m->flags = p[20];
  return true;
}

uint8_t pack_wheel_command(const WheelCommandMsg& m, uint8_t* out) {
  put_u32(out, static_cast<uint32_t>(m.left_mrad_s));
  put_u32(out + 4, static_cast<uint32_t>(m.right_mrad_s));
  return kWheelCommandBytes;
}

bool unpack_wheel_command(const uint8_t* p, uint8_t length, WheelCommandMsg* m) {
  if (length != kWheelCommandBytes) {
    return false;
  }
  m->left_mrad_s = static_cast<int32_t>(get_u32(p));
  m->right_mrad_s = static_cast<int32_t>(get_u32(p + 4));
  return true;
}

uint8_t pack_sensor_report(const SensorReportMsg& m, uint8_t* out) {
  put_u32(out, m.mcu_time_us);
  put_u32(out + 4, static_cast<uint32_t>(m.left_counts));
  put_u32(out + 8, static_cast<uint32_t>(m.right_counts));
  put_u32(out + 12, static_cast<uint32_t>(m.imu_yaw_urad));
  put_u32(out + 16, static_cast<uint32_t>(m.imu_yaw_rate_urad_s));
  put_u16(out + 20, m.status);
  put_u16(out + 22, m.last_command_seq);
  put_u16(out + 24, m.boot_tag);
  return kSensorReportBytes;
}

bool unpack_sensor_report(const uint8_t* p, uint8_t length, SensorReportMsg* m) {
  if (length != kSensorReportBytes) {
    return false;
  }
  m->mcu_time_us = get_u32(p);
  m->left_counts = static_cast<int32_t>(get_u32(p + 4));
  m->right_counts = static_cast<int32_t>(get_u32(p + 8));
  m->imu_yaw_urad = static_cast<int32_t>(get_u32(p + 12));
  m->imu_yaw_rate_urad_s = static_cast<int32_t>(get_u32(p + 16));
  m->status = get_u16(p + 20);
  m->last_command_seq = get_u16(p + 22);
  m->boot_tag = get_u16(p + 24);
  return true;
}

uint8_t pack_heartbeat(const HeartbeatMsg& m, uint8_t* out) {
  put_u32(out, m.uptime_ms);
  return kHeartbeatBytes;
}

bool unpack_heartbeat(const uint8_t* p, uint8_t length, HeartbeatMsg* m) {
  if (length != kHeartbeatBytes) {
    return false;
  }
  m->uptime_ms = get_u32(p);
  return true;
}

uint8_t pack_status(const StatusMsg& m, uint8_t* out) {
  out[0] = m.fault_code;
  put_u16(out + 1, m.status);
  put_u16(out + 3, m.detail);
  return kStatusBytes;
}

bool unpack_status(const uint8_t* p, uint8_t length, StatusMsg* m) {
  if (length != kStatusBytes) {
    return false;
  }
  m->fault_code = p[0];
  m->status = get_u16(p + 1);
  m->detail = get_u16(p + 3);
  return true;
}

}  // namespace protocol
}  // namespace ddmr
