// The record that survives a reset (boot_record.hpp), placed where a reset leaves it alone.

#include "boot.hpp"

namespace ddmr {
namespace firmware {

// In .noinit: neither the C runtime nor the Arduino Mega's stk500v2 bootloader writes it.
// That bootloader uses a few bytes at the start of SRAM (its globals, which are our .data)
// and its stack at the top; .noinit follows our .bss, in between. If it were ever
// overwritten, the check words fail and the counts restart in a new epoch: never wrong.
BootRecord g_record __attribute__((section(".noinit")));
BootOutcome g_boot;

}  // namespace firmware
}  // namespace ddmr
