#pragma once

// One control period, the same in `ddmr sim` and in `ddmr run`'s control thread:
// estimate the state from the sensor reading, sample the reference, run the controller,
// and turn the twist into saturated wheel speeds. Real-time safe after start().

#include "ddmr/control/controller.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/loop/state_predictor.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::loop {

/// What a scenario sets of the tracking step (scenario::Scenario::tracking); the robot
/// description gives the rest of TrackingStepConfig. Not the controller's: it shapes the
/// reference every controller is given.
struct TrackingOptions {
  /// Feed-forward lead: the desired twist is taken this far ahead, to make up for the wheel
  /// motors' lag and the command latency. 0 = the paper's (no lead). YAML:
  /// controller.feedforward_lead_s, 0..1 s.
  double feedforward_lead_s = 0.0;
  /// Latency compensation (YAML: controller.prediction): the controller acts on the pose
  /// predicted prediction.horizon_s() ahead, against the reference at that instant.
  /// Exclusive with feedforward_lead_s (the loader refuses both).
  PredictionConfig prediction;
};

struct TrackingStepConfig {
  kinematics::DiffDriveGeometry geometry;
  double wheel_speed_max_rad_s = 10.0;
  TrackingOptions options;
};

struct TrackingResult {
  trajectory::ReferenceSample reference;
  estimation::EstimatedState estimate;
  control::ControllerOutput control;
  kinematics::WheelSpeeds wheel_command;
  bool saturated = false;  ///< the wheel command was scaled down to the wheel limit
  bool finished = false;   ///< t is past the end of the reference
};

class TrackingStep {
 public:
  /// References are kept: all three must outlive this object.
  TrackingStep(const trajectory::ReferenceTable& reference, control::Controller& controller,
               estimation::OdometryEstimator& estimator, const TrackingStepConfig& config) noexcept
      : reference_(reference),
        controller_(controller),
        estimator_(estimator),
        config_(config),
        predictor_(config.geometry, config.options.prediction) {}

  /// Reset the controller and align the estimator to `initial`. Real-time safe.
  void start(const kinematics::Pose2& initial, const estimation::EstimatorInput& first) noexcept;

  /// After an outage: reset the controller (bumpless restart). The estimator is left as it
  /// is: its next update takes the count deltas across the outage, so the motion made
  /// meanwhile is kept (counts of one odometry epoch are continuous). Real-time safe.
  void resume() noexcept;

  /// One period at time t_s (since the start of the trajectory) with the measured period
  /// dt_s. With `ground_truth` non-null the estimator is bypassed (the ideal plant of the
  /// paper's simulation); otherwise the state comes from `reading`, carried forward by
  /// `reading_age_s` (how old the newest frame is) at the measured twist. Real-time safe.
  [[nodiscard]] TrackingResult step(double t_s, double dt_s,
                                    const estimation::EstimatorInput& reading,
                                    const kinematics::Pose2* ground_truth = nullptr,
                                    double reading_age_s = 0.0) noexcept;

  /// A period that does not control (a hold): folds `reading` into the estimate as step()
  /// would, without running the controller, so that what such a period reports is the robot
  /// as measured; the next step() takes the count deltas from here. Real-time safe.
  const estimation::EstimatedState& observe(const estimation::EstimatorInput& reading) noexcept {
    return estimator_.update(reading);
  }
  /// The estimate as of the newest reading folded in (not carried forward).
  [[nodiscard]] const estimation::EstimatedState& estimate() const noexcept {
    return estimator_.state();
  }

  [[nodiscard]] const trajectory::ReferenceTable& reference() const noexcept { return reference_; }

  /// The predictor's latency from the next step on (StatePredictor::set_latency_s); the
  /// reference's lead follows it. Real-time safe.
  void set_prediction_latency_s(double latency_s) noexcept { predictor_.set_latency_s(latency_s); }
  [[nodiscard]] double prediction_latency_s() const noexcept {
    return predictor_.config().latency_s;
  }

 private:
  const trajectory::ReferenceTable& reference_;
  control::Controller& controller_;
  estimation::OdometryEstimator& estimator_;
  TrackingStepConfig config_;
  StatePredictor predictor_;
};

}  // namespace ddmr::loop
