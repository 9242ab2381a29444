#pragma once

// One Foxglove client's outgoing messages, in the order they were queued: the protocol's
// control messages (Server Info, Advertise, Unadvertise, Status: text frames), which are never
// dropped, and its data (Message Data, Time: binary frames), of which at most `data_capacity`
// wait; when full, the oldest data message is dropped and counted, so that a slow client sees
// the newest samples, with gaps. One order for both, so that no data of a channel follows its
// Unadvertise. At most `control_capacity` control messages wait: past that push_control
// refuses (the caller closes a client that reads nothing). Thread-safe: any thread pushes, the
// client's I/O thread pops; short locks, no waiting otherwise.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "ddmr/web/outgoing_queue.hpp"

namespace ddmr::web {

class FoxgloveQueue {
 public:
  struct Frame {
    SharedMessage bytes;
    bool text = false;  ///< a control message (a text frame), else data (binary)
  };

  /// Both capacities >= 1.
  FoxgloveQueue(std::size_t data_capacity, std::size_t control_capacity);

  /// False (nothing queued) when control_capacity control messages already wait.
  bool push_control(SharedMessage message);
  /// Appends; when data_capacity data messages wait, drops the oldest of them first.
  void push_data(SharedMessage message);
  /// The oldest frame, or nothing when empty.
  std::optional<Frame> pop();

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::uint64_t dropped() const;

 private:
  const std::size_t data_capacity_;
  const std::size_t control_capacity_;
  mutable std::mutex mutex_;
  std::deque<Frame> frames_;
  std::size_t data_ = 0;
  std::size_t control_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace ddmr::web
