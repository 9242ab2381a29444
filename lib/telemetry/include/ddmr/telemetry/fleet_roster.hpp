#pragma once

// Every robot a monitor has heard of on a domain, with its latest state, loop statistics
// and event, when it was last heard and whether it is gone. One roster serves the terminal
// view and the web view of `ddmr monitor`. A robot is gone at once when its run's final
// state (done, fault, stopped) arrives, or when nothing of it arrived for `gone_after_ns`
// (a robot that crashed or left the network). A later sample brings it back: a gone robot
// only returns for a state that is not final (a new run with that id), or, if it went
// silent, for any sample. Times are the caller's monotonic clock in ns, so that the rules
// are tested without waiting. Not thread-safe: one thread owns it. Not real-time safe.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

struct RosterEntry {
  std::string robot_id;
  std::optional<RobotState> state;
  std::optional<LoopStats> stats;
  std::optional<Event> last_event;
  std::uint64_t state_samples = 0;  ///< state samples received
  std::int64_t last_seen_ns = 0;    ///< any sample, on the caller's clock
  bool gone = false;
  /// Why it is gone: "done", "fault", "stopped" (its final state) or "silent".
  std::string gone_reason;
};

class FleetRoster {
 public:
  static constexpr std::int64_t kDefaultGoneAfterNs = 3'000'000'000;

  explicit FleetRoster(std::int64_t gone_after_ns = kDefaultGoneAfterNs);

  void on_state(const RobotState& s, std::int64_t now_ns);
  void on_stats(const LoopStats& l, std::int64_t now_ns);
  void on_event(const Event& e, std::int64_t now_ns);

  /// Marks robots silent for longer than gone_after_ns gone; returns the ids that went
  /// gone in this call.
  std::vector<std::string> expire(std::int64_t now_ns);

  /// Sorted by robot id.
  [[nodiscard]] const std::vector<RosterEntry>& robots() const noexcept { return robots_; }
  [[nodiscard]] const RosterEntry* find(std::string_view robot_id) const noexcept;
  [[nodiscard]] std::int64_t gone_after_ns() const noexcept { return gone_after_ns_; }

  /// True for the run states a run's last sample carries: done, fault, stopped.
  [[nodiscard]] static bool is_final(RunState s) noexcept;

 private:
  RosterEntry& entry(const std::string& robot_id, std::int64_t now_ns);

  std::int64_t gone_after_ns_;
  std::vector<RosterEntry> robots_;
};

}  // namespace ddmr::telemetry
