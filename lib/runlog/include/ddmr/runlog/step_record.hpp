#pragma once

// One row of the run log: the same columns for `ddmr sim` and `ddmr run`.

#include <array>
#include <ostream>
#include <string_view>

#include "ddmr/estimation/pose_covariance.hpp"
#include "ddmr/loop/tracking_step.hpp"

namespace ddmr::runlog {

struct StepRecord {
  double t_s = 0.0;
  trajectory::ReferenceSample reference;
  kinematics::Pose2 estimate;
  estimation::PoseCovariance estimate_covariance;  ///< of `estimate`
  kinematics::Pose2 truth;
  kinematics::TrackingError error;  ///< robot frame, as the controller saw it
  double position_error_m = 0.0;    ///< |reference - truth|
  double heading_error_rad = 0.0;   ///< reference - truth, wrapped
  control::PidGains gains;
  kinematics::Twist command;
  kinematics::WheelSpeeds wheel_command;
  kinematics::WheelSpeeds wheel_measured;
  estimation::EstimateHealth estimate_health;  ///< not a CSV column: the summary's
};

/// Fills a record from one tracking step and the plant's ground truth. The truth errors
/// (position_error_m, heading_error_rad) compare the truth with the reference at the truth's
/// own instant: `reference_at_truth`, when the truth is older than the step (`ddmr run`: a
/// report's pose reaches the cycle a link latency and a wait later, and comparing it with the
/// cycle's reference would add v x that age along the path); null: the step's reference (the
/// simulator's truth is of the step's instant).
[[nodiscard]] StepRecord make_record(
    double t_s, const loop::TrackingResult& r, const kinematics::Pose2& truth,
    const kinematics::WheelSpeeds& wheel_measured,
    const trajectory::ReferenceSample* reference_at_truth = nullptr) noexcept;

/// The CSV header line (no newline) and one row (no newline). The estimate's covariance is
/// the last six columns (cov_xx, cov_xy, cov_yy in m^2, cov_xt, cov_yt in m rad, cov_tt in
/// rad^2), after every column an older log has, so readers by position or name read both.
[[nodiscard]] std::string_view csv_header() noexcept;
void write_csv_row(std::ostream& out, const StepRecord& r);

}  // namespace ddmr::runlog
