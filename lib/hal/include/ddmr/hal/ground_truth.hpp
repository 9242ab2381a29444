#pragma once

// What a simulated board knows and a real one cannot measure: the robot's true pose and wheel
// speeds at the instant of one sensor report. Only simulated backends fill it (read through
// RobotLink::read_ground_truth); it travels beside its SensorFrame, never inside it, so that
// nothing that steers can read it. It exists for the run log (x_true, ... in the CSV) and the
// run's errors against the truth. Trivially copyable (it crosses the same SPSC queue as its
// frame).

#include <cstdint>

#include "ddmr/kinematics/pose.hpp"

namespace ddmr::hal {

struct GroundTruth {
  bool valid = false;              ///< false: this backend has no ground truth (a real board)
  std::uint32_t sequence = 0;      ///< the SensorFrame::sequence it belongs to
  kinematics::Pose2 pose;          ///< true pose when the report was taken
  kinematics::WheelSpeeds wheels;  ///< true wheel speeds then
  /// CLOCK_MONOTONIC when the report was taken: the instant of `pose`, which is older than
  /// the control cycle that uses the frame by the link's latency and the frame's wait.
  std::int64_t taken_ns = 0;
};

}  // namespace ddmr::hal
