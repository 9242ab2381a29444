#pragma once

// One web client's outgoing messages: bounded, and never a reason for the producer (the
// monitor's DDS reading thread) to wait on the client. When the client falls behind and the
// queue is full, the oldest message is dropped and counted, so that a slow client sees the
// newest samples, with gaps. push and pop take a short lock and never block otherwise.
// Thread-safe: any thread pushes, the client's I/O thread pops.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

namespace ddmr::web {

/// A message shared by every client's queue: encoded once.
using SharedMessage = std::shared_ptr<const std::string>;

class OutgoingQueue {
 public:
  /// `capacity` >= 1 messages.
  explicit OutgoingQueue(std::size_t capacity);

  /// Appends; when full, drops the oldest first. False when a message was dropped.
  bool push(SharedMessage message);
  /// The oldest message, or null when empty.
  SharedMessage pop();

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::uint64_t dropped() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<SharedMessage> messages_;
  std::uint64_t dropped_ = 0;
};

}  // namespace ddmr::web
