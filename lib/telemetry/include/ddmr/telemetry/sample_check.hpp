#pragma once

// What a sample received from DDS must be before any ddmr process uses it (`ddmr run`'s
// command reader and duplicate-id look, `ddmr monitor`, `monitor --web`, `ddmr ctl`): its
// robot id by the configured-id rule (scenario/robot_id.hpp), every enum inside its IDL
// enum, every number finite, its text bounded, its stamp not in the future beyond any clock
// error. A publisher of another version, a broken one or an attacker on an unsecured domain
// can send anything the IDL can carry. Not real-time safe (the reason is a std::string).

#include <cstdint>
#include <string>

#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

/// The longest event text accepted: ddmr's own are under 500 bytes (an acknowledgement names
/// a 160-byte sender).
inline constexpr std::size_t kEventTextMaxBytes = 1024;
/// A stamp (CLOCK_REALTIME of the publisher) further ahead of the receiver's clock than this
/// is not a clock error but a lie. Behind is allowed: a robot without a real-time clock boots
/// with an old time until NTP sets it.
inline constexpr std::uint64_t kStampAheadMaxNs = 24ull * 3600 * 1'000'000'000;

/// A state's covariance (six entries, so symmetric by construction) must have variances >= 0
/// and be positive semi-definite: its correlations at most 1 and its correlation matrix's
/// determinant at least 0, each within this slack (the rounding of a propagated covariance).
inline constexpr double kCovarianceSlack = 1e-6;

/// Empty when the sample may be used, else why not ("robot_id: ...", "e_m: not finite").
/// `now_wall_ns`: the receiver's CLOCK_REALTIME.
[[nodiscard]] std::string sample_problem(const RobotState& s, std::uint64_t now_wall_ns);
[[nodiscard]] std::string sample_problem(const LoopStats& s, std::uint64_t now_wall_ns);
[[nodiscard]] std::string sample_problem(const Event& s, std::uint64_t now_wall_ns);
/// A command's kind is not checked here: an unknown kind is answered (refused), not dropped.
[[nodiscard]] std::string sample_problem(const Command& s, std::uint64_t now_wall_ns);

}  // namespace ddmr::telemetry
