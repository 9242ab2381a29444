#ifndef DDMR_FIRMWARE_BOOT_HPP
#define DDMR_FIRMWARE_BOOT_HPP

// The AVR side of boot_record.hpp: the record in SRAM's .noinit section, and what this boot
// announces in HELLO. AVR only.

#include <stdint.h>

#include "boot_record.hpp"
#include "ddmr/protocol/crc32.hpp"

extern "C" uint8_t __heap_start;  // the linker's end of .noinit: SRAM nobody has written

namespace ddmr {
namespace firmware {

/// What survives a reset: the encoder counters (which the encoder interrupts update in
/// place, encoders.cpp), boot_id and count_epoch.
extern BootRecord g_record;
/// This boot's boot_id, count_epoch, reset cause and flags, set by boot_start().
extern BootOutcome g_boot;

/// Applies boot_record_start() to the record as the reset left it, with `reset_cause` as
/// MCUSR read at boot. Call with interrupts off, before encoders_init(): no encoder edge may
/// change the counters under it.
/// The entropy for a power-on boot_id is a CRC of 1 KiB of SRAM past .noinit, below the
/// stack: SRAM powers up in a pattern that differs from chip to chip and, in part, from one
/// power-on to the next. Inline: called once, from main(), whose frame it shares (82 bytes
/// less flash than a call).
inline void boot_start(uint8_t reset_cause) {
  g_boot = boot_record_start(g_record, reset_cause, protocol::crc32(0, &__heap_start, 1024));
}

}  // namespace firmware
}  // namespace ddmr

#endif
