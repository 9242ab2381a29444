#pragma once

// The subscriber side of ddmr's telemetry, for `ddmr monitor` (and tests): readers of the
// robot state, loop statistics and events, filtered by robot id. Works from any machine on
// the network. Not real-time safe.

#include <memory>
#include <optional>
#include <string>

#include "ddmr/telemetry/dds_config.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

class DdsMonitor {
 public:
  /// `robot_filter` empty: every robot. Throws DdsError.
  DdsMonitor(const DdsConfig& config, std::string robot_filter);
  ~DdsMonitor();

  /// The next unread sample of each topic, if any (non-blocking).
  std::optional<RobotState> take_state();
  std::optional<LoopStats> take_stats();
  std::optional<Event> take_event();

  /// Blocks up to timeout_ms until any reader has data. True if some arrived.
  bool wait(int timeout_ms);

  /// Writers the readers ever matched (all topics): 0 when nothing on the domain would (or,
  /// secured, was allowed to) talk to this monitor.
  [[nodiscard]] int matched_writers() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ddmr::telemetry
