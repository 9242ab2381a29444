#pragma once

// The operator's side of the command topic, for `ddmr ctl`: a writer of commands addressed
// to one robot, and readers of that robot's state (to know it is there) and events (its
// acknowledgements). Not real-time safe.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "ddmr/runtime/operator_command.hpp"
#include "ddmr/telemetry/dds_config.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

class DdsOperator {
 public:
  /// Throws DdsError (also when access control refuses this identity the command writer).
  /// `on_rejected`: as DdsMonitor's.
  DdsOperator(const DdsConfig& config, std::string robot_id,
              std::function<void(const std::string&)> on_rejected = {});
  ~DdsOperator();

  /// Blocks until a state sample of the robot arrived, a reader of the commands matched the
  /// writer and this process's events reader matched a writer (so that the answer cannot be
  /// missed), up to timeout_ms. False on timeout: no such robot on the domain (or it cannot
  /// be reached).
  bool wait_for_robot(int timeout_ms);

  /// Sends one command; returns its sequence (random per process, then +1 per command).
  std::uint32_t send(runtime::OperatorCommandKind kind);

  /// The robot's acknowledgement (accepted or refused) of `sequence`, up to timeout_ms: the
  /// event that names this process's command writer and `sequence` (Event.command_writer,
  /// command_number), never one matched by its text.
  std::optional<Event> wait_ack(std::uint32_t sequence, int timeout_ms);

  /// Samples refused at the boundary (receive_boundary.hpp).
  [[nodiscard]] std::uint64_t rejected() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ddmr::telemetry
