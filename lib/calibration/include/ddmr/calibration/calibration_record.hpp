#pragma once

// What the calibration run records, all of it from the robot's own sensors: at every stop the
// wheels' encoder counts and the IMU yaw, averaged over two halves of the stop (the drift of
// the IMU shows between them). The legs between the stops are known from the plan; what a
// person measures by hand (the length of each straight leg) comes beside it (GeometryFit).

#include <cstdint>
#include <vector>

#include "ddmr/calibration/procedure.hpp"
#include "ddmr/kinematics/robot_description.hpp"

namespace ddmr::calibration {

/// The IMU yaw over part of a stop: its mean (unwrapped, continuous across the whole run),
/// the mean time and the scatter of the samples about the mean.
struct YawWindow {
  int samples = 0;
  double t_mean_s = 0.0;
  double yaw_mean_rad = 0.0;
  double yaw_variance_rad2 = 0.0;  ///< of one sample (n - 1 in the denominator)
};

struct RestRecord {
  YawWindow first;               ///< the first half of the stop, after settling
  YawWindow second;              ///< the second half
  std::int64_t left_counts = 0;  ///< cumulative, at the end of the stop
  std::int64_t right_counts = 0;
  /// The largest change of either wheel's counts while it was recorded: a wheel that still
  /// turned (not settled, pushed) makes the stop useless.
  std::int64_t count_spread = 0;
};

struct CalibrationRecord {
  std::vector<RestRecord> rests;
  /// motions[i] is what the robot did between rests[i] and rests[i + 1] (kStraight or kSpin).
  std::vector<Segment::Kind> motions;
  /// The robot's (ProcedureDriver copies robot.encoder_counts_per_rev in).
  double encoder_counts_per_rev = kinematics::kDefaultEncoderCountsPerRev;
};

}  // namespace ddmr::calibration
