#pragma once

// The summary of a run: errors against ground truth over the motion (from the start of
// the reference to its end), peak wheel speed and distances. Shared by `sim` and `run`.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "ddmr/runlog/step_record.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::runlog {

struct RunSummary {
  std::string controller;
  std::string plant;
  double rate_hz = 0.0;
  double e_max_m = 0.0;
  double e_rms_m = 0.0;
  double heading_err_max_rad = 0.0;
  double contour_err_max_m = 0.0;
  double wheel_speed_max_rad_s = 0.0;
  double path_length_m = 0.0;       ///< distance the robot travelled (ground truth)
  double reference_length_m = 0.0;  ///< arc length of the desired path
  double duration_s = 0.0;          ///< of the reference motion
  double final_error_m = 0.0;       ///< position error at the last step
  /// The maxima over the motion from kSettledFrom_s on: what is left once a start offset
  /// (or any start-up transient) has been corrected.
  double e_max_settled_m = 0.0;
  double heading_err_max_settled_rad = 0.0;
  static constexpr double kSettledFrom_s = 5.0;
  /// The same errors of the estimate (reference - estimate): what the controller sees and
  /// answers for. They differ from the above by the estimator's own error (a wrong wheel
  /// radius, slip, IMU drift), which no gain corrects; `ddmr tune` costs these.
  double e_max_estimate_m = 0.0;
  double e_rms_estimate_m = 0.0;
  double heading_err_max_estimate_rad = 0.0;
  double e_max_estimate_settled_m = 0.0;
  double heading_err_max_estimate_settled_rad = 0.0;
  long steps = 0;
  long saturated_steps = 0;
  /// The estimate's own uncertainty at the last step: the 3-sigma semi-axes of its position
  /// ellipse and its heading's 3-sigma (estimation::position_ellipse).
  double final_position_3sigma_major_m = 0.0;
  double final_position_3sigma_minor_m = 0.0;
  double final_heading_3sigma_rad = 0.0;
  /// RMS of the wheel-command rate of change over the motion: the control effort.
  double command_rate_rms_rad_s2 = 0.0;
  /// What the errors are measured against ("the simulated robot's ground truth", "the
  /// estimate ..."); printed first when set (`ddmr run`), so no number stands unqualified.
  std::string measured_against;
  /// The estimate's health at its worst over the run (estimator.kind: filter; ok for the
  /// complementary), as it was when it first got there: its reason and since when.
  estimation::EstimateHealth estimate_health;
};

/// Accumulates RunSummary from StepRecords. Keeps no per-step storage, so it is
/// real-time safe per add().
class RunMetrics {
 public:
  RunMetrics(const trajectory::NurbsCurve& curve, double reference_duration_s,
             double reference_length_m, bool contour_error = true) noexcept;
  void add(const StepRecord& r, bool saturated) noexcept;
  [[nodiscard]] RunSummary summary() const;

 private:
  const trajectory::NurbsCurve& curve_;
  RunSummary s_;
  double sum_e2_ = 0.0;
  double sum_estimate_e2_ = 0.0;
  long in_motion_ = 0;
  bool have_last_ = false;
  bool contour_ = true;
  kinematics::Pose2 last_truth_;
  estimation::PoseCovariance last_covariance_;
  kinematics::WheelSpeeds last_command_;
  double last_t_ = 0.0;
  double sum_rate2_ = 0.0;
};

/// Human-readable block, one metric per line.
void print_summary(std::ostream& out, const RunSummary& s);
/// The summary's estimate line: nothing when ok, else the level, since when and why.
void print_estimate_health(std::ostream& out, const estimation::EstimateHealth& h);
/// A flat JSON object with the keys e_max_m, e_rms_m, heading_err_max_rad,
/// contour_err_max_m, wheel_speed_max_rad_s, path_length_m, duration_s and the rest.
void write_summary_json(std::ostream& out, const RunSummary& s);

/// A count the JSON carries beside the summary (`ddmr run`: the loop's and the link's,
/// docs/counters.md). `key` is a string literal.
struct SummaryCounter {
  const char* key;
  std::uint64_t value;
};
/// The same object with `counters` as further keys, after saturated_steps.
void write_summary_json(std::ostream& out, const RunSummary& s,
                        const std::vector<SummaryCounter>& counters);

}  // namespace ddmr::runlog
