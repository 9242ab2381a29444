#include "ddmr/runtime/control_cycle.hpp"

#include <algorithm>

#include "ddmr/kinematics/tracking_error.hpp"

namespace ddmr::runtime {
namespace {

estimation::EstimatorInput to_input(const hal::SensorFrame& f) noexcept {
  return {
      static_cast<double>(f.mcu_time_us) * 1e-6, f.left_counts,       f.right_counts, f.imu_yaw_rad,
      (f.status & hal::kStatusImuValid) != 0,    f.imu_yaw_rate_rad_s};
}

}  // namespace

double ControlCycle::command_scale(std::int64_t age_ns, const ControlCycleConfig& c) noexcept {
  // No non-zero command from a report older than link.degraded_after_ns (docs/protocol.md,
  // "Report age on the board's clock"): the ramp ends there, and begins half way to it.
  const std::int64_t zero_at = c.link.degraded_after_ns;
  const std::int64_t ramp_from = zero_at / 2;
  if (age_ns >= zero_at) {
    return 0.0;
  }
  if (age_ns <= ramp_from) {
    return 1.0;
  }
  return static_cast<double>(zero_at - age_ns) / static_cast<double>(zero_at - ramp_from);
}

std::int64_t ControlCycle::frame_age_ns(std::int64_t now_ns) const noexcept {
  return now_ns - sample_.frame.board_sample_host_ns;
}

ControlCycle::ControlCycle(loop::TrackingStep& tracking, rt::SpscQueue<SensorSample>& sensors,
                           rt::SpscQueue<hal::WheelCommand>& commands,
                           rt::SpscQueue<StateSample>& telemetry,
                           const ControlCycleConfig& config) noexcept
    : tracking_(tracking),
      sensors_(sensors),
      commands_(commands),
      telemetry_(telemetry),
      config_(config),
      gate_(config.operator_heartbeat_ns, config.unsecured_commands) {}

void ControlCycle::send(const kinematics::WheelSpeeds& w, std::int64_t now_ns,
                        bool from_report) noexcept {
  hal::WheelCommand c;
  c.sequence = ++command_sequence_;
  c.left_rad_s = w.left_rad_s;
  c.right_rad_s = w.right_rad_s;
  c.host_send_ns = now_ns;
  if (from_report) {
    c.sensor_receive_ns = sample_.frame.host_receive_ns;
    c.valid_until_ns = sample_.frame.board_sample_host_ns + config_.link.degraded_after_ns;
  }
  (void)commands_.try_push(c);  // a full queue is counted in its drops
}

void ControlCycle::finish(RunState state, Fault fault, const rt::CycleInfo& info,
                          bool sampled) noexcept {
  send({}, info.woke_ns);
  const bool started = state_.load(std::memory_order_relaxed) != RunState::kWaitingForSensor;
  // The final sample is this period's: the one it already made (a completed run), or one
  // made now from the newest frame (a stop or a fault comes in a period of its own).
  StateSample last =
      sampled || !started
          ? last_sample_
          : resting_sample(info, hal::link_health(frame_age_ns(info.woke_ns), config_.link), state,
                           fault);
  fault_.store(fault, std::memory_order_release);
  state_.store(state, std::memory_order_release);
  last.cycle = info.index;
  last.record.command = {};
  last.record.wheel_command = {};
  last.run_state = static_cast<std::uint8_t>(state);
  last.fault = static_cast<std::uint8_t>(fault);
  last.stop_requested = stopped_by_request_;
  last.final = true;
  (void)telemetry_.try_push(last);
}

StateSample ControlCycle::resting_sample(const rt::CycleInfo& info, hal::LinkHealth link,
                                         RunState state, Fault fault) noexcept {
  const hal::SensorFrame& frame = sample_.frame;
  // A fresh frame of the run's odometry epoch goes into the estimate as a tracking period's
  // would (one of another epoch never: the estimate is lost), so that the log shows the
  // wheels and the pose as measured now, not the last tracking period's values repeated.
  if (fresh_ && frame.odometry_epoch == odometry_epoch_) {
    (void)tracking_.observe(to_input(frame));
    fresh_ = false;
  }
  const estimation::EstimatedState& estimate = tracking_.estimate();
  const double t = t_s_.load(std::memory_order_relaxed);  // the reference is held here
  loop::TrackingResult r;                                 // no command: all zero
  r.reference = tracking_.reference().sample(t);          // a table lookup
  r.estimate = estimate;
  r.control.error = kinematics::tracking_error(
      {r.reference.x_m, r.reference.y_m, r.reference.theta_rad}, estimate.pose);
  r.control.gains = last_sample_.record.gains;  // the controller's, as it last ran
  const hal::GroundTruth& truth = sample_.truth;
  const bool has_truth = truth.valid && truth.sequence == frame.sequence;
  StateSample s;
  s.cycle = info.index;
  s.record = runlog::make_record(t, r, has_truth ? truth.pose : estimate.pose,
                                 has_truth ? truth.wheels : estimate.wheel_speeds);
  s.has_truth = has_truth;
  s.link = link;
  s.sensor_sequence = frame.sequence;
  s.run_state = static_cast<std::uint8_t>(state);
  s.fault = static_cast<std::uint8_t>(fault);
  s.estimate_level = static_cast<std::uint8_t>(estimate.health.level);
  s.estimate_reason = static_cast<std::uint8_t>(estimate.health.reason);
  last_sample_ = s;
  return s;
}

void ControlCycle::push_holding_sample(const rt::CycleInfo& info, hal::LinkHealth link) noexcept {
  (void)telemetry_.try_push(resting_sample(info, link, RunState::kHolding, Fault::kLinkLost));
}

bool ControlCycle::take_newest_frame(const rt::CycleInfo& info) noexcept {
  const std::int64_t now = info.woke_ns;
  if (info.index == 0) {
    first_cycle_ns_ = now;
  }
  const bool fresh = sensors_.pop_latest(sample_) > 0;
  fresh_ = fresh;
  have_frame_ = have_frame_ || fresh;
  if (fresh && config_.frame_age != nullptr) {
    config_.frame_age->record_ns(frame_age_ns(now));
  }
  return fresh;
}

void ControlCycle::take_operator_stop() noexcept {
  if (gate_.stop_requested()) {
    stop_requested_.store(true, std::memory_order_relaxed);
  }
}

ControlCycle::Next ControlCycle::start_or_end(const rt::CycleInfo& info, bool fresh) noexcept {
  const std::int64_t now = info.woke_ns;
  const hal::SensorFrame& frame = sample_.frame;
  if (state_.load(std::memory_order_relaxed) == RunState::kWaitingForSensor) {
    if (stop_requested_.load(std::memory_order_relaxed)) {
      stopped_by_request_ = true;
      finish(RunState::kDone, Fault::kNone, info);
      return Next::kEnd;
    }
    if (!have_frame_) {
      if (now - first_cycle_ns_ > config_.start_timeout_ns) {
        finish(RunState::kFault, Fault::kNoSensor, info);
        return Next::kEnd;
      }
      return Next::kWait;
    }
    tracking_.start(config_.initial_pose, to_input(frame));
    start_ns_ = now + config_.rest_ns;  // the reference starts after the rest
    odometry_epoch_ = frame.odometry_epoch;
    state_.store(RunState::kTracking, std::memory_order_release);
  } else if (fresh && frame.odometry_epoch != odometry_epoch_) {
    // The board's counts broke: the robot moved while nothing counted. Never steer from a
    // pose that is no longer known; stop and say so.
    estimate_lost_at_s_.store(t_s_.load(std::memory_order_relaxed), std::memory_order_relaxed);
    finish(RunState::kFault, Fault::kEstimateLost, info);
    return Next::kEnd;
  }
  if (config_.link_refused != nullptr && config_.link_refused->load(std::memory_order_relaxed)) {
    finish(RunState::kFault, Fault::kLinkRefused, info);
    return Next::kEnd;
  }
  if (fresh && (frame.status & hal::kStatusMotorFault) != 0) {
    finish(RunState::kFault, Fault::kMotorFault, info);
    return Next::kEnd;
  }

  if (!fresh) {
    periods_without_frame_.store(periods_without_frame_.load(std::memory_order_relaxed) + 1,
                                 std::memory_order_relaxed);
  }
  if (stop_requested_.load(std::memory_order_relaxed)) {
    stopped_by_request_ = true;
    finish(RunState::kDone, Fault::kNone, info);
    return Next::kEnd;
  }
  return Next::kControl;
}

ControlCycle::Next ControlCycle::judge_link(const rt::CycleInfo& info, bool fresh,
                                            hal::LinkHealth& link) noexcept {
  const std::int64_t now = info.woke_ns;
  link = hal::link_health(frame_age_ns(now), config_.link);
  if (state_.load(std::memory_order_relaxed) == RunState::kTracking &&
      link == hal::LinkHealth::kLost) {
    link_faults_.store(link_faults_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    outage_start_ns_ = now;
    fault_.store(Fault::kLinkLost, std::memory_order_release);
    state_.store(RunState::kHolding, std::memory_order_release);
  }
  if (state_.load(std::memory_order_relaxed) == RunState::kHolding) {
    if (now - outage_start_ns_ > config_.max_outage_ns) {
      finish(RunState::kFault, Fault::kLinkLost, info);
      return Next::kEnd;
    }
    if (!fresh || link != hal::LinkHealth::kOk) {
      send({}, now);  // keep the wheels stopped
      push_holding_sample(info, link);
      return Next::kWait;
    }
    // Frames flow again, in the same odometry epoch (checked in start_or_end): the estimator
    // takes the count deltas across the outage, so the motion made meanwhile is kept. Resume
    // where the reference stopped, bumplessly.
    tracking_.resume();
    paused_ns_ += now - outage_start_ns_;
    state_.store(RunState::kTracking, std::memory_order_release);
  }
  return Next::kControl;
}

bool ControlCycle::held_for_operator(const rt::CycleInfo& info, hal::LinkHealth link) noexcept {
  if (gate_.holding()) {
    hold_for_operator(info, link);
    return true;
  }
  if (operator_held_) {
    operator_held_ = false;
    tracking_.resume();  // bumpless, as after an outage
  }
  return false;
}

double ControlCycle::reference_time(const rt::CycleInfo& info, hal::LinkHealth link) noexcept {
  if (link == hal::LinkHealth::kDegraded) {
    // Frames are late: hold the reference where it is rather than let it run away from a
    // robot whose pose is no longer being measured.
    paused_ns_ += info.since_last_ns;
  }
  const double t = static_cast<double>(info.woke_ns - start_ns_ - paused_ns_) * 1e-9;
  t_s_.store(t, std::memory_order_relaxed);
  return t;
}

loop::TrackingResult ControlCycle::control(const rt::CycleInfo& info, double t) noexcept {
  const hal::SensorFrame& frame = sample_.frame;
  const double dt = static_cast<double>(info.since_last_ns) * 1e-9;
  const std::int64_t age_ns = frame_age_ns(info.woke_ns);
  const double age = static_cast<double>(age_ns) * 1e-9;
  if (config_.prediction_latency_s != nullptr) {  // latency_s: auto (PredictionLatency)
    tracking_.set_prediction_latency_s(
        config_.prediction_latency_s->load(std::memory_order_relaxed));
  }
  loop::TrackingResult r = tracking_.step(t, dt, to_input(frame), nullptr, age);
  const double scale = command_scale(age_ns, config_);
  if (scale < 1.0) {
    r.wheel_command.left_rad_s *= scale;
    r.wheel_command.right_rad_s *= scale;
    ramped_periods_.store(ramped_periods_.load(std::memory_order_relaxed) + 1,
                          std::memory_order_relaxed);
  }
  return r;
}

void ControlCycle::push_tracking_sample(const rt::CycleInfo& info, double t,
                                        const loop::TrackingResult& r,
                                        hal::LinkHealth link) noexcept {
  const hal::SensorFrame& frame = sample_.frame;
  StateSample sample;
  sample.cycle = info.index;
  // The ground truth, when the backend has one for this very frame, goes to the log only;
  // without it the log's "true" columns are the estimate (as `ddmr sim` has no other).
  const hal::GroundTruth& truth = sample_.truth;
  const bool has_truth = truth.valid && truth.sequence == frame.sequence;
  // The truth is the pose when the report was taken: compare it with the reference of that
  // instant (a table lookup, no allocation), not of this cycle's.
  trajectory::ReferenceSample reference_then = r.reference;
  if (has_truth && truth.taken_ns > 0) {
    const double t_then = t - static_cast<double>(info.woke_ns - truth.taken_ns) * 1e-9;
    reference_then = tracking_.reference().sample(std::max(0.0, t_then));
  }
  sample.record =
      runlog::make_record(t, r, has_truth ? truth.pose : r.estimate.pose,
                          has_truth ? truth.wheels : r.estimate.wheel_speeds, &reference_then);
  sample.saturated = r.saturated;
  sample.has_truth = has_truth;
  sample.link = link;
  sample.sensor_sequence = frame.sequence;
  sample.run_state = static_cast<std::uint8_t>(RunState::kTracking);
  sample.estimate_level = static_cast<std::uint8_t>(r.estimate.health.level);
  sample.estimate_reason = static_cast<std::uint8_t>(r.estimate.health.reason);
  last_sample_ = sample;
  (void)telemetry_.try_push(sample);
}

bool ControlCycle::operator()(const rt::CycleInfo& info) noexcept {
  const bool fresh = take_newest_frame(info);
  take_operator_commands(info);
  take_operator_stop();
  if (const Next n = start_or_end(info, fresh); n != Next::kControl) {
    return n == Next::kWait;
  }
  hal::LinkHealth link = hal::LinkHealth::kOk;
  if (const Next n = judge_link(info, fresh, link); n != Next::kControl) {
    return n == Next::kWait;
  }
  if (held_for_operator(info, link)) {
    return true;
  }
  if (info.woke_ns < start_ns_ + paused_ns_) {
    // The rest before the motion (longer by an outage in it): the wheels held, the frames
    // folded into the estimate.
    send({}, info.woke_ns);
    (void)telemetry_.try_push(resting_sample(info, link, RunState::kTracking, Fault::kNone));
    return true;
  }
  const double t = reference_time(info, link);
  const loop::TrackingResult r = control(info, t);
  if (r.estimate.health.level == estimation::EstimateLevel::kLost) {
    // The filter's own uncertainty is past what may be steered from: stop and say so.
    push_tracking_sample(info, t, r, link);
    estimate_lost_at_s_.store(t, std::memory_order_relaxed);
    finish(RunState::kFault, Fault::kEstimateLost, info, true);
    return false;
  }
  send(r.wheel_command, info.woke_ns, true);
  push_tracking_sample(info, t, r, link);
  if (t >= tracking_.reference().duration_s() + config_.settle_s) {
    finish(RunState::kDone, Fault::kNone, info, true);
    return false;
  }
  return true;
}

}  // namespace ddmr::runtime
