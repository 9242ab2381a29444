#pragma once

// What a page opened in the middle of a run is sent first: one robot's trace so far (pose,
// reference, errors, gains, wheel speeds against time), in bounded memory. It keeps every
// sample until `capacity` points, then every other one of those and every second sample
// from then on, and so on: the whole run at an even, coarser spacing. Not thread-safe.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::web {

struct TracePoint {
  double t_s, x_m, y_m, ref_x_m, ref_y_m, e_x_m, e_y_m, e_theta_rad, e_m, kp, ki, kd;
  double wheel_left_cmd_rad_s, wheel_right_cmd_rad_s, wheel_left_rad_s, wheel_right_rad_s;
};

class TraceHistory {
 public:
  /// `capacity` >= 2 points.
  explicit TraceHistory(std::size_t capacity = 2048);

  void add(const telemetry::RobotState& s);
  /// A new run with this id (its time went back): the old trace is dropped.
  void clear();

  [[nodiscard]] const std::vector<TracePoint>& points() const noexcept { return points_; }
  /// 1: every sample kept; 2: every second; ...
  [[nodiscard]] std::uint64_t stride() const noexcept { return stride_; }

 private:
  std::size_t capacity_;
  std::vector<TracePoint> points_;
  std::uint64_t stride_ = 1;
  std::uint64_t seen_ = 0;
};

}  // namespace ddmr::web
