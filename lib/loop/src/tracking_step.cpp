#include "ddmr/loop/tracking_step.hpp"

namespace ddmr::loop {

void TrackingStep::start(const kinematics::Pose2& initial,
                         const estimation::EstimatorInput& first) noexcept {
  controller_.reset();
  predictor_.reset();
  estimator_.reset(initial, first);
}

void TrackingStep::resume() noexcept {
  controller_.reset();
  predictor_.reset();
}

TrackingResult TrackingStep::step(double t_s, double dt_s,
                                  const estimation::EstimatorInput& reading,
                                  const kinematics::Pose2* ground_truth,
                                  double reading_age_s) noexcept {
  TrackingResult r;
  (void)estimator_.update(reading);
  r.estimate = estimator_.extrapolated(reading_age_s);
  if (ground_truth != nullptr) {
    r.estimate.pose = *ground_truth;
  }
  r.reference = reference_.sample(t_s);
  r.finished = t_s >= reference_.duration_s();
  control::ControllerInput in;
  in.desired = {r.reference.x_m, r.reference.y_m, r.reference.theta_rad};
  in.estimate = r.estimate.pose;
  if (predictor_.config().enabled()) {
    // Act on the robot as it will be when this command reaches the motors, against the
    // reference at that instant; the twist one motor lag further on.
    const trajectory::ReferenceSample ahead =
        reference_.sample(t_s + predictor_.config().horizon_s());
    const trajectory::ReferenceSample lead =
        reference_.sample(t_s + predictor_.config().twist_lead_s());
    in.desired = {ahead.x_m, ahead.y_m, ahead.theta_rad};
    in.desired_twist = {lead.v_m_s, lead.omega_rad_s};
    in.estimate = predictor_.predict(t_s, r.estimate.pose, r.estimate.wheel_speeds);
  } else if (config_.options.feedforward_lead_s > 0.0) {
    // Feed forward the twist the reference will have one actuator delay from now, so that
    // the lagging wheels reach it on time; the pose error is still taken now.
    const trajectory::ReferenceSample ahead =
        reference_.sample(t_s + config_.options.feedforward_lead_s);
    in.desired_twist = {ahead.v_m_s, ahead.omega_rad_s};
  } else {
    in.desired_twist = {r.reference.v_m_s, r.reference.omega_rad_s};
  }
  in.dt_s = dt_s;
  r.control = controller_.step(in);
  r.wheel_command = kinematics::inverse_kinematics(config_.geometry, r.control.command);
  r.saturated = kinematics::saturate_wheel_speeds(r.wheel_command, config_.wheel_speed_max_rad_s);
  predictor_.record(t_s, r.wheel_command);
  return r;
}

}  // namespace ddmr::loop
