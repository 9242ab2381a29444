#include "ddmr/telemetry/fleet_roster.hpp"

#include <algorithm>

namespace ddmr::telemetry {

FleetRoster::FleetRoster(std::int64_t gone_after_ns) : gone_after_ns_(gone_after_ns) {}

bool FleetRoster::is_final(RunState s) noexcept {
  return s == RUN_STATE_DONE || s == RUN_STATE_FAULT || s == RUN_STATE_STOPPED;
}

RosterEntry& FleetRoster::entry(const std::string& robot_id, std::int64_t now_ns) {
  auto it =
      std::lower_bound(robots_.begin(), robots_.end(), robot_id,
                       [](const RosterEntry& e, const std::string& id) { return e.robot_id < id; });
  if (it == robots_.end() || it->robot_id != robot_id) {
    it = robots_.insert(it, RosterEntry{});
    it->robot_id = robot_id;
  }
  it->last_seen_ns = std::max(it->last_seen_ns, now_ns);
  return *it;
}

void FleetRoster::on_state(const RobotState& s, std::int64_t now_ns) {
  RosterEntry& e = entry(s.robot_id(), now_ns);
  e.state = s;
  ++e.state_samples;
  if (is_final(s.run_state())) {
    e.gone = true;
    e.gone_reason = s.run_state() == RUN_STATE_DONE    ? "done"
                    : s.run_state() == RUN_STATE_FAULT ? "fault"
                                                       : "stopped";
  } else {
    e.gone = false;
    e.gone_reason.clear();
  }
}

void FleetRoster::on_stats(const LoopStats& l, std::int64_t now_ns) {
  RosterEntry& e = entry(l.robot_id(), now_ns);
  e.stats = l;
  if (e.gone && e.gone_reason == "silent") {
    e.gone = false;
    e.gone_reason.clear();
  }
}

void FleetRoster::on_event(const Event& ev, std::int64_t now_ns) {
  RosterEntry& e = entry(ev.robot_id(), now_ns);
  e.last_event = ev;
  if (e.gone && e.gone_reason == "silent") {
    e.gone = false;
    e.gone_reason.clear();
  }
}

std::vector<std::string> FleetRoster::expire(std::int64_t now_ns) {
  std::vector<std::string> went;
  for (RosterEntry& e : robots_) {
    if (!e.gone && now_ns - e.last_seen_ns > gone_after_ns_) {
      e.gone = true;
      e.gone_reason = "silent";
      went.push_back(e.robot_id);
    }
  }
  return went;
}

const RosterEntry* FleetRoster::find(std::string_view robot_id) const noexcept {
  auto it =
      std::lower_bound(robots_.begin(), robots_.end(), robot_id,
                       [](const RosterEntry& e, std::string_view id) { return e.robot_id < id; });
  return it != robots_.end() && it->robot_id == robot_id ? &*it : nullptr;
}

}  // namespace ddmr::telemetry
