#pragma once

// The rule for a robot id (`telemetry.robot_id`, `ddmr run --robot-id`): the DDS key of every
// ddmr topic, written unquoted into `ddmr monitor`'s lines and CSV.

#include <cstddef>
#include <string>

namespace ddmr::scenario {

/// Fast DDS's generated type support (fastddsgen 2.x, lib/telemetry/idl) sizes the key buffer
/// of every ddmr topic for an unbounded `@key string robot_id` of at most 255 bytes
/// (getKeyMaxCdrSerializedSize: 4 + 255 + 1). A longer id overruns it when the first sample
/// is written: Fast CDR throws from inside DDS and `ddmr run` aborts (exit 134).
inline constexpr std::size_t kRobotIdMaxBytes = 255;

/// Empty when `id` is a valid robot id (1..255 letters, digits, '-', '_', '.'), else why not.
[[nodiscard]] std::string robot_id_problem(const std::string& id);

}  // namespace ddmr::scenario
