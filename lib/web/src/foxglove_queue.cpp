#include "ddmr/web/foxglove_queue.hpp"

#include <stdexcept>

namespace ddmr::web {

FoxgloveQueue::FoxgloveQueue(std::size_t data_capacity, std::size_t control_capacity)
    : data_capacity_(data_capacity), control_capacity_(control_capacity) {
  if (data_capacity == 0 || control_capacity == 0)
    throw std::invalid_argument("FoxgloveQueue: capacities must be at least 1");
}

bool FoxgloveQueue::push_control(SharedMessage message) {
  std::lock_guard lock(mutex_);
  if (control_ >= control_capacity_)
    return false;
  frames_.push_back({std::move(message), true});
  ++control_;
  return true;
}

void FoxgloveQueue::push_data(SharedMessage message) {
  SharedMessage evicted;  // released outside the lock
  std::lock_guard lock(mutex_);
  if (data_ >= data_capacity_) {
    for (auto it = frames_.begin(); it != frames_.end(); ++it) {
      if (!it->text) {  // the oldest data message: control ones stay
        evicted = std::move(it->bytes);
        frames_.erase(it);
        --data_;
        ++dropped_;
        break;
      }
    }
  }
  frames_.push_back({std::move(message), false});
  ++data_;
}

std::optional<FoxgloveQueue::Frame> FoxgloveQueue::pop() {
  std::lock_guard lock(mutex_);
  if (frames_.empty())
    return std::nullopt;
  Frame f = std::move(frames_.front());
  frames_.pop_front();
  --(f.text ? control_ : data_);
  return f;
}

std::size_t FoxgloveQueue::size() const {
  std::lock_guard lock(mutex_);
  return frames_.size();
}

std::uint64_t FoxgloveQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace ddmr::web
