#pragma once

// The messages of the web view, as JSON text: the one place where RobotState, LoopStats,
// Event and the roster become what the page reads (lib/web/assets/monitor.js). Every
// message is an object with "type": "state", "latest", "stats", "event", "roster" or "history", and
// "robot" for the per-robot ones. Field names are the IDL's, units in the names (SI: m,
// rad, s; latencies in us); enums are the words `ddmr monitor` prints. Numbers are rounded
// to 7 significant digits, which is below what any field is measured to and keeps a state
// message near 600 bytes.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "ddmr/telemetry/fleet_roster.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"
#include "ddmr/web/trace_history.hpp"
#include "ddmr/web/web_server_stats.hpp"

namespace ddmr::web {

[[nodiscard]] double round_significant(double value, int digits = 7) noexcept;

[[nodiscard]] nlohmann::json to_json(const telemetry::RobotState& s);
[[nodiscard]] nlohmann::json to_json(const telemetry::LoopStats& l);
[[nodiscard]] nlohmann::json to_json(const telemetry::Event& e);

[[nodiscard]] std::string state_message(const telemetry::RobotState& s);
/// The same fields, "type": "latest": a new page's current state, already in its history.
[[nodiscard]] std::string latest_state_message(const telemetry::RobotState& s);
[[nodiscard]] std::string stats_message(const telemetry::LoopStats& l);
[[nodiscard]] std::string event_message(const telemetry::Event& e);
/// Every robot (id, state, link, |e|, wake p99, samples, age, gone and why, last event),
/// the DDS domain and the server's counters.
[[nodiscard]] std::string roster_message(const telemetry::FleetRoster& roster, std::int64_t now_ns,
                                         int domain_id, const WebServerStats& web);
/// One robot's trace so far, column by column ("points": {"t_s": [...], "x_m": [...], ...}).
[[nodiscard]] std::string history_message(const std::string& robot_id, const TraceHistory& h);

}  // namespace ddmr::web
