#pragma once

// The robot's reader of operator commands (topic ddmr/commands): each command addressed to
// this robot is stamped on arrival, named by its sender's identity (PeerIdentities) and
// pushed to the control thread's SPSC queue. Fast DDS calls the listener on its receive
// threads, possibly several, so the queue's one producer is a mutex-guarded section here;
// the control thread only pops. A full queue drops the command (counted by the queue).
// Commands for other robots are ignored: they are not ours to answer. Every sample passes
// the receive boundary first (receive_boundary.hpp): a malformed one is counted and reported,
// and nothing thrown below escapes into Fast DDS's thread.

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <mutex>
#include <string>

#include "ddmr/rt/spsc_queue.hpp"
#include "ddmr/runtime/operator_command.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"
#include "ddmr/telemetry/peer_identities.hpp"
#include "ddmr/telemetry/receive_boundary.hpp"

namespace ddmr::telemetry {

/// The wire's CommandKind as the runtime's; false for a value outside it.
[[nodiscard]] bool from_wire(CommandKind wire, runtime::OperatorCommandKind& out) noexcept;
[[nodiscard]] CommandKind to_wire(runtime::OperatorCommandKind k) noexcept;

class CommandReader final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  /// `secured`: the participant is on a DDS Security domain that admits only authenticated
  /// participants, so every command's sender is authenticated.
  CommandReader(std::string robot_id, const PeerIdentities& peers, ReceiveBoundary& boundary,
                rt::SpscQueue<runtime::OperatorCommand>& queue, bool secured)
      : robot_id_(std::move(robot_id)),
        peers_(peers),
        boundary_(boundary),
        queue_(queue),
        secured_(secured) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) noexcept override;

 private:
  std::string robot_id_;
  const PeerIdentities& peers_;
  ReceiveBoundary& boundary_;
  rt::SpscQueue<runtime::OperatorCommand>& queue_;
  std::mutex producer_;
  bool secured_;
};

}  // namespace ddmr::telemetry
