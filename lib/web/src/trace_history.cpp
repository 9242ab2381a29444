#include "ddmr/web/trace_history.hpp"

#include <stdexcept>

namespace ddmr::web {

TraceHistory::TraceHistory(std::size_t capacity) : capacity_(capacity) {
  if (capacity < 2) {
    throw std::invalid_argument("TraceHistory: capacity must be at least 2");
  }
  points_.reserve(capacity);
}

void TraceHistory::clear() {
  points_.clear();
  stride_ = 1;
  seen_ = 0;
}

void TraceHistory::add(const telemetry::RobotState& s) {
  if (!points_.empty() && s.t_s() < points_.back().t_s) {
    clear();
  }
  if (seen_++ % stride_ != 0) {
    return;
  }
  if (points_.size() == capacity_) {  // keep every other point, and from now on every 2nd
    std::size_t kept = 0;
    for (std::size_t i = 0; i < points_.size(); i += 2) {
      points_[kept++] = points_[i];
    }
    points_.resize(kept);
    stride_ *= 2;
    if ((seen_ - 1) % stride_ != 0) {
      return;
    }
  }
  points_.push_back({s.t_s(), s.x_m(), s.y_m(), s.ref_x_m(), s.ref_y_m(), s.e_x_m(), s.e_y_m(),
                     s.e_theta_rad(), s.e_m(), s.kp(), s.ki(), s.kd(), s.wheel_left_cmd_rad_s(),
                     s.wheel_right_cmd_rad_s(), s.wheel_left_rad_s(), s.wheel_right_rad_s()});
}

}  // namespace ddmr::web
