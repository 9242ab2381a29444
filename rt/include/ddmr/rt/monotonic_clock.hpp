#pragma once

#include <cstdint>

namespace ddmr::rt {

/// CLOCK_MONOTONIC in nanoseconds. Real-time safe (a vDSO call, no syscall on Linux).
[[nodiscard]] std::int64_t monotonic_ns() noexcept;

/// Sleeps until the absolute CLOCK_MONOTONIC time `deadline_ns`, resuming after signals.
/// Blocking by design: the one sleep a periodic real-time loop makes.
void sleep_until_ns(std::int64_t deadline_ns) noexcept;

}  // namespace ddmr::rt
