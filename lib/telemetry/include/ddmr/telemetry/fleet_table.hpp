#pragma once

// The terminal view of a fleet (`ddmr monitor` on a terminal): a header line and one line
// per robot of the roster, in id order: id, run state, |e|, link health, the loop's wake-up
// p99, and how long ago it was last heard, or that it is gone and why. Not real-time safe.

#include <cstdint>
#include <string>

#include "ddmr/telemetry/fleet_roster.hpp"

namespace ddmr::telemetry {

/// Lines end in '\n'. Unknown values (no state or no statistics yet) are "-".
[[nodiscard]] std::string format_fleet_table(const FleetRoster& roster, std::int64_t now_ns);

}  // namespace ddmr::telemetry
