#include "ddmr/web/outgoing_queue.hpp"

#include <stdexcept>

namespace ddmr::web {

OutgoingQueue::OutgoingQueue(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) {
    throw std::invalid_argument("OutgoingQueue: capacity must be at least 1");
  }
}

bool OutgoingQueue::push(SharedMessage message) {
  SharedMessage evicted;  // released outside the lock
  std::lock_guard lock(mutex_);
  const bool full = messages_.size() >= capacity_;
  if (full) {
    evicted = std::move(messages_.front());
    messages_.pop_front();
    ++dropped_;
  }
  messages_.push_back(std::move(message));
  return !full;
}

SharedMessage OutgoingQueue::pop() {
  std::lock_guard lock(mutex_);
  if (messages_.empty()) {
    return nullptr;
  }
  SharedMessage m = std::move(messages_.front());
  messages_.pop_front();
  return m;
}

std::size_t OutgoingQueue::size() const {
  std::lock_guard lock(mutex_);
  return messages_.size();
}

std::uint64_t OutgoingQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace ddmr::web
