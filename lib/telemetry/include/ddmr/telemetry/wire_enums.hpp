#pragma once

// The IDL enums of ddmr_telemetry.idl (RunState, LinkHealth, EventKind, LinkState): from
// ddmr's own enums on the publisher side, and their words on the monitor side. The
// conversions are explicit switches, so that a new enumerator upstream is a -Wswitch
// warning here, never a silently shifted value on the wire. A received value outside the
// enum (another version's publisher) reads as "?".

#include <cstdint>

#include "ddmr/hal/link_health.hpp"
#include "ddmr/hal/link_status.hpp"
#include "ddmr/runtime/run_state.hpp"
#include "ddmr/runtime/telemetry_sink.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

[[nodiscard]] RunState to_wire(runtime::RunState s) noexcept;
/// StateSample::run_state holds a runtime::RunState; a value outside it is sent as fault.
[[nodiscard]] RunState run_state_to_wire(std::uint8_t run_state) noexcept;
/// A sample's state on the wire: its run state, but stopped for the final sample of a run
/// stopped on request (runtime has no such state: such a run ends done).
[[nodiscard]] RunState run_state_to_wire(const runtime::StateSample& s) noexcept;
[[nodiscard]] LinkHealth to_wire(hal::LinkHealth h) noexcept;
[[nodiscard]] EventKind to_wire(runtime::EventKind k) noexcept;
[[nodiscard]] LinkState to_wire(hal::LinkState s) noexcept;

/// The words `ddmr monitor` prints: the same as runtime's and hal's to_string.
[[nodiscard]] const char* to_string(RunState s) noexcept;  ///< "waiting", "tracking", ...
[[nodiscard]] const char* to_string(LinkHealth h) noexcept;
[[nodiscard]] const char* to_string(EventKind k) noexcept;
[[nodiscard]] const char* to_string(LinkState s) noexcept;

}  // namespace ddmr::telemetry
