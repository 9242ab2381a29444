#pragma once

// The subscriber side of ddmr's telemetry, for `ddmr monitor` (and tests): readers of the
// robot state, loop statistics and events, filtered by robot id. Works from any machine on
// the network. Not real-time safe.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "ddmr/telemetry/dds_config.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

class DdsMonitor {
 public:
  /// `robot_filter` empty: every robot. `on_rejected` gets one line (escaped) for the first
  /// rejected sample of each sender (receive_boundary.hpp), on the taking thread. Throws
  /// DdsError.
  DdsMonitor(const DdsConfig& config, std::string robot_filter,
             std::function<void(const std::string&)> on_rejected = {});
  ~DdsMonitor();

  /// The next unread sample of each topic that passed its check (sample_check.hpp), if any
  /// (non-blocking, never throws).
  std::optional<RobotState> take_state();
  std::optional<LoopStats> take_stats();
  std::optional<Event> take_event();

  /// Blocks up to timeout_ms until any reader has data. True if some arrived.
  bool wait(int timeout_ms);

  /// Writers the readers ever matched (all topics): 0 when nothing on the domain would (or,
  /// secured, was allowed to) talk to this monitor.
  [[nodiscard]] int matched_writers() const;

  /// Samples refused at the boundary so far, and the report of the newest first rejection.
  [[nodiscard]] std::uint64_t rejected() const noexcept;
  [[nodiscard]] std::string last_rejection() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ddmr::telemetry
