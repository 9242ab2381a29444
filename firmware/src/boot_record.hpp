#ifndef DDMR_FIRMWARE_BOOT_RECORD_HPP
#define DDMR_FIRMWARE_BOOT_RECORD_HPP

// What the board keeps across a reset, and what it tells the host about it in HELLO
// (docs/protocol.md; the rules are those of protocol v2: boot_id, count_epoch, reset_cause,
// flags). The record lives in SRAM's .noinit section, which the C runtime does not clear: an
// external (DTR), watchdog or JTAG reset leaves it as it was; a power loss leaves noise.
// The encoder counters are in it, so the counts survive exactly when nothing moved.
// Portable C++11 (also compiled by the host's unit test); the AVR glue is in boot.{hpp,cpp}.

#include <stdint.h>

#include "ddmr/protocol/crc32.hpp"
#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"
#include "quadrature.hpp"

namespace ddmr {
namespace firmware {

/// "DDB" and the record's layout version: another firmware's record (after a flash) whose
/// layout differs is not taken for ours.
const uint32_t kBootRecordMagic = 0x44444201u;
/// `motion` at rest. Any other value, the garbage of a power loss included, means moving: a
/// single byte, so that a reset cannot catch it half-written.
const uint8_t kMotionAtRest = 0x5Au;
const uint8_t kMotionMoving = 0xA5u;
/// The MCUSR bits HELLO reports (protocol::ResetCause); JTRF and the rest are left out.
const uint8_t kResetCauseMask = 0x0Fu;

struct BootRecord {
  uint32_t magic;
  uint32_t boot_id;
  uint32_t count_epoch;
  uint32_t header_crc;  ///< CRC-32 of magic, boot_id, count_epoch (little-endian)
  /// kMotionAtRest when, at the last control period, the motors were off and no wheel
  /// moved. Written every control period; not covered by header_crc.
  volatile uint8_t motion;
  QuadratureCounter left;
  QuadratureCounter right;
};

/// What this boot announces in HELLO.
struct BootOutcome {
  uint32_t boot_id;
  uint32_t count_epoch;
  uint8_t reset_cause;  ///< protocol::ResetCause bits, as MCUSR read at boot
  uint8_t flags;        ///< protocol::HelloFlag bits
};

inline uint32_t boot_record_header_crc(const BootRecord& r) {
  uint8_t bytes[12];
  protocol::put_u32(bytes, r.magic);
  protocol::put_u32(bytes + 4, r.boot_id);
  protocol::put_u32(bytes + 8, r.count_epoch);
  return protocol::crc32(0, bytes, sizeof bytes);
}

inline bool boot_record_header_valid(const BootRecord& r) {
  return r.magic == kBootRecordMagic && r.header_crc == boot_record_header_crc(r);
}

/// MurmurHash3's finaliser: every input bit flips about half of the output bits.
inline uint32_t boot_mix32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x85EBCA6Bu;
  x ^= x >> 13;
  x *= 0xC2B2AE35u;
  x ^= x >> 16;
  return x;
}

/// boot_id and count_epoch are never 0, so that a host may use 0 for "none yet".
inline uint32_t boot_nonzero(uint32_t x) {
  return x == 0 ? 1u : x;
}

/// At boot, before the encoder interrupts are enabled: reads the record as the reset left
/// it, applies protocol v2's rules, and rewrites it for this boot.
///  - Header invalid (power-on noise, another firmware's record): counts 0, boot_id and
///    count_epoch drawn from `entropy` (e.g. a CRC of uninitialised SRAM) mixed with the
///    record's previous contents; flags 0.
///  - Header valid: boot_id + 1. After a power-on or brown-out (`reset_cause`), or when a
///    counter fails its check: counts 0, count_epoch + 1, CountsKept clear. Otherwise the
///    counts are kept (CountsKept); count_epoch is kept if the wheels were at rest at the
///    last control period, + 1 if not (MovingAtReset: edges were missed while down).
/// `motion` is left "moving" until the first control period has measured the wheels.
inline BootOutcome boot_record_start(BootRecord& r, uint8_t reset_cause, uint32_t entropy) {
  BootOutcome o;
  o.reset_cause = static_cast<uint8_t>(reset_cause & kResetCauseMask);
  o.flags = 0;
  const bool header = boot_record_header_valid(r);
  const bool power_lost = (reset_cause & (protocol::kResetPowerOn | protocol::kResetBrownOut)) != 0;
  const bool counts =
      header && !power_lost && quadrature_valid(r.left) && quadrature_valid(r.right);
  const bool moving = header && r.motion != kMotionAtRest;
  if (header) {
    o.boot_id = boot_nonzero(r.boot_id + 1);
    o.count_epoch = (counts && !moving) ? r.count_epoch : boot_nonzero(r.count_epoch + 1);
  } else {
    const uint32_t seed = boot_mix32(entropy ^ boot_mix32(r.boot_id ^ r.count_epoch));
    o.boot_id = boot_nonzero(seed);
    o.count_epoch = boot_nonzero(boot_mix32(seed ^ 0x9E3779B9u));
  }
  if (counts) {
    o.flags = static_cast<uint8_t>(o.flags | protocol::kHelloCountsKept);
  } else {
    quadrature_set(r.left, 0);
    quadrature_set(r.right, 0);
  }
  if (moving) {
    o.flags = static_cast<uint8_t>(o.flags | protocol::kHelloMovingAtReset);
  }
  r.magic = kBootRecordMagic;
  r.boot_id = o.boot_id;
  r.count_epoch = o.count_epoch;
  r.header_crc = boot_record_header_crc(r);
  r.motion = kMotionMoving;
  return o;
}

/// Every control period, after the motors were set: `moving` when a motor is driven
/// (non-zero PWM) or a wheel's count changed since the last period.
inline void boot_record_set_motion(BootRecord& r, bool moving) {
  r.motion = moving ? kMotionMoving : kMotionAtRest;
}

}  // namespace firmware
}  // namespace ddmr

#endif
