#pragma once

// What `ddmr monitor` prints of the samples it receives: one line per sample (`state`,
// `event`, `stats`), one CSV row per state sample, and the live view of a terminal. Every
// string in a sample came off the network (robot ids, event texts, the link's last error and
// the board's event): each goes through ddmr::text's rule (ddmr/text/untrusted_text.hpp), so
// that whatever its bytes, a line holds only printable ASCII and '\n', nothing a terminal
// obeys, and stays the line it is:
//  - `robot=ID` is one whitespace-free token: the rule, with ' ' also as \x20 ("" if empty);
//  - `text="..."`, `link_error="..."`, `board="..."` are one quoted field ('"' is \");
//  - the CSV's robot_id is one bare field: the rule, with ',' as \x2c and '"' as \x22.
// Each escaped field is cut (at a whole escape, marked "...") so that a line stays a line.
// Not real-time safe (allocates).

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>

#include "ddmr/telemetry/fleet_roster.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

/// The most bytes of a robot id on a line, escaped (a legal id, <= 255 bytes, fits).
inline constexpr std::size_t kLineIdMaxBytes = 256;
/// The most bytes of an event text, link error or board event on a line, escaped.
inline constexpr std::size_t kLineTextMaxBytes = 512;

/// `state robot=ID cycle=N t=.. x=.. y=.. theta=.. e_mm=.. e_theta_deg=.. kp=.. ki=.. kd=..
/// v=.. omega=.. link=WORD state=WORD\n`.
[[nodiscard]] std::string format_state_line(const RobotState& s);
/// `event robot=ID number=N kind=WORD text="..."\n`.
[[nodiscard]] std::string format_event_line(const Event& e);
/// `stats robot=ID cycles=N ... link_error="..." board="..."\n`.
[[nodiscard]] std::string format_stats_line(const LoopStats& l);

/// The header of `ddmr monitor --csv`, '\n' included.
[[nodiscard]] std::string_view state_csv_header() noexcept;
/// One row under that header, '\n' included; link and state as the wire's numbers.
[[nodiscard]] std::string format_state_csv_row(const RobotState& s);

/// What the live view shows besides the samples: the domain, the --robot filter (empty:
/// all; printed escaped, it is the operator's but may be pasted from anywhere) and the
/// number of state samples so far.
struct LiveViewHeader {
  int domain = 0;
  std::string robot;
  std::uint64_t samples = 0;
};

/// The robot whose detail the live view shows: `robot`'s if not empty (null if unknown),
/// else the first live one by id, else the first one.
[[nodiscard]] const RosterEntry* shown_robot(const FleetRoster& roster, std::string_view robot);

/// The whole live view, '\n'-terminated lines, without the screen's clear (the caller's):
/// a header, the fleet table (fleet_table.hpp), the shown robot's state and loop statistics,
/// and `events` (oldest first), one line each.
[[nodiscard]] std::string format_live_view(const FleetRoster& roster, std::int64_t now_ns,
                                           const std::deque<Event>& events,
                                           const LiveViewHeader& header);

}  // namespace ddmr::telemetry
