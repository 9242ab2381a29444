#include "ddmr/telemetry/fleet_table.hpp"

#include <cstdio>

#include "ddmr/telemetry/wire_enums.hpp"

namespace ddmr::telemetry {

namespace {

// A robot id comes off the network: ddmr's own are [A-Za-z0-9._-], but any participant on an
// unsecured domain can send bytes that a terminal would obey (escape sequences).
std::string printable(const std::string& id) {
  std::string out = id;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      c = '?';
    }
  }
  return out;
}

}  // namespace

std::string format_fleet_table(const FleetRoster& roster, std::int64_t now_ns) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-20s %-9s %9s  %-8s %12s  %s\n", "robot", "state", "e mm",
                "link", "wake p99 us", "last seen");
  out += line;
  for (const RosterEntry& r : roster.robots()) {
    char e_mm[32] = "-";
    char p99[32] = "-";
    const char* state = "-";
    const char* link = "-";
    if (r.state) {
      std::snprintf(e_mm, sizeof e_mm, "%.3f", r.state->e_m() * 1e3);
      state = to_string(r.state->run_state());
      link = to_string(r.state->link_health());
    }
    if (r.stats) {
      std::snprintf(p99, sizeof p99, "%.0f", r.stats->wake_p99_us());
    }
    char seen[64];
    if (r.gone) {
      std::snprintf(seen, sizeof seen, "gone (%s)", r.gone_reason.c_str());
    } else {
      std::snprintf(seen, sizeof seen, "%.1f s ago",
                    static_cast<double>(now_ns - r.last_seen_ns) * 1e-9);
    }
    std::snprintf(line, sizeof line, "%-20.20s %-9s %9s  %-8s %12s  %s\n",
                  printable(r.robot_id).c_str(), state, e_mm, link, p99, seen);
    out += line;
  }
  return out;
}

}  // namespace ddmr::telemetry
