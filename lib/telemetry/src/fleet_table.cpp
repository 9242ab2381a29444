#include "ddmr/telemetry/fleet_table.hpp"

#include <cstdio>

#include "ddmr/telemetry/wire_enums.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::telemetry {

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
    // An id comes off the network: any participant on an unsecured domain can send bytes a
    // terminal would obey. Escaped by the one rule, cut to its column at a whole escape.
    std::snprintf(line, sizeof line, "%-20s %-9s %9s  %-8s %12s  %s\n",
                  text::escaped(r.robot_id, 20).c_str(), state, e_mm, link, p99, seen);
    out += line;
  }
  return out;
}

}  // namespace ddmr::telemetry
