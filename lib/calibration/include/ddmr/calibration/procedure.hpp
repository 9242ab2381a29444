#pragma once

// The calibration run, planned: stops, straight legs forward and back, spins one way and the
// other (docs/calibration.md). Each leg is undone by the next, so that what the legs have in
// common (the IMU's drift, a turn on every straight) separates from what changes sign (the
// geometry). Built once at start-up; the plan is data, driven by ProcedureDriver.

#include <vector>

namespace ddmr::calibration {

struct ProcedureConfig {
  double rest_s = 3.0;      ///< each stop, the first settle_s of it not recorded
  double settle_s = 0.5;    ///< the wheels come to rest (motor lag, command latency)
  double straight_m = 2.0;  ///< each straight leg, by the odometry the robot believes
  double straight_speed_m_s = 0.2;
  double straight_accel_m_s2 = 0.25;
  double heading_gain_1_s = 2.0;  ///< the straight legs hold the IMU heading they start with
  double spin_turns = 2.0;        ///< each spin in place, by the odometry the robot believes
  double spin_rate_rad_s = 1.5;
  double spin_accel_rad_s2 = 2.0;
  int repeats = 2;  ///< of (straight +, straight -, spin +, spin -), each followed by a stop
};

/// One piece of the plan. `sign` is +1 (forward, counter-clockwise) or -1. A leg's speed
/// (m/s for a straight, rad/s for a spin) follows a trapezoid: up at `accel` to `peak`, then
/// down, covering the leg's length or angle in `duration_s` (a triangle when too short).
struct Segment {
  enum class Kind { kRest, kStraight, kSpin };
  Kind kind = Kind::kRest;
  double start_s = 0.0;
  double duration_s = 0.0;
  double sign = 1.0;
  double peak = 0.0;
  double accel = 0.0;

  /// The trapezoid's speed at `t_s` into the segment (0 outside it), signed. Real-time safe.
  [[nodiscard]] double speed_at(double t_s) const noexcept;
};

/// rest, then `repeats` x (straight +, rest, straight -, rest, spin +, rest, spin -, rest).
/// Throws std::invalid_argument for a non-positive or non-finite setting.
[[nodiscard]] std::vector<Segment> make_plan(const ProcedureConfig& config);

/// The plan's total duration.
[[nodiscard]] double plan_duration_s(const std::vector<Segment>& plan) noexcept;

}  // namespace ddmr::calibration
