#include "ddmr/loop/tracking_step.hpp"

namespace ddmr::loop {

void TrackingStep::start(const kinematics::Pose2& initial,
                         const estimation::EstimatorInput& first) noexcept {
  controller_.reset();
  estimator_.reset(initial, first);
}

void TrackingStep::resume() noexcept {
  controller_.reset();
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
  if (config_.options.feedforward_lead_s > 0.0) {
    // Feed forward the twist the reference will have one actuator delay from now, so that
    // the lagging wheels reach it on time; the pose error is still taken now.
    const trajectory::ReferenceSample ahead =
        reference_.sample(t_s + config_.options.feedforward_lead_s);
    in.desired_twist = {ahead.v_m_s, ahead.omega_rad_s};
  } else {
    in.desired_twist = {r.reference.v_m_s, r.reference.omega_rad_s};
  }
  in.estimate = r.estimate.pose;
  in.dt_s = dt_s;
  r.control = controller_.step(in);
  r.wheel_command = kinematics::inverse_kinematics(config_.geometry, r.control.command);
  r.saturated = kinematics::saturate_wheel_speeds(r.wheel_command, config_.wheel_speed_max_rad_s);
  return r;
}

}  // namespace ddmr::loop
