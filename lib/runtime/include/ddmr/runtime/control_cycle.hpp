#pragma once

// The body of the control thread, one call per period: take the newest sensor frame,
// judge the link's health from its age on the board's clock (the one place it is judged:
// now minus the frame's board_sample_host_ns, never its arrival), estimate, sample the
// reference, control, push a wheel command to the I/O thread and a state sample to
// telemetry. After construction it never allocates, locks, logs or blocks
// (tests/runtime/control_cycle_rt_test.cpp counts).

#include <atomic>
#include <cstdint>

#include "ddmr/hal/link_health.hpp"
#include "ddmr/hal/wheel_command.hpp"
#include "ddmr/loop/tracking_step.hpp"
#include "ddmr/rt/latency_histogram.hpp"
#include "ddmr/rt/periodic_loop.hpp"
#include "ddmr/rt/spsc_queue.hpp"
#include "ddmr/runtime/operator_command.hpp"
#include "ddmr/runtime/operator_gate.hpp"
#include "ddmr/runtime/run_state.hpp"
#include "ddmr/runtime/sensor_sample.hpp"
#include "ddmr/runtime/state_sample.hpp"

namespace ddmr::runtime {

struct ControlCycleConfig {
  /// The run's one set of link thresholds (run_session builds it from run.link_degraded_s
  /// and run.link_timeout_s): hal::link_health judges each period by them, and the ramp-down
  /// (command_scale) ends at link.degraded_after_ns: no non-zero command is computed from a
  /// report older than that on the board's clock.
  hal::LinkHealthThresholds link;
  /// Set by the I/O thread when the board on the link was refused (null: never).
  const std::atomic<bool>* link_refused = nullptr;
  std::int64_t start_timeout_ns = 5'000'000'000;
  double settle_s = 0.5;
  /// How long the link may stay lost before the run is abandoned (0: at once).
  std::int64_t max_outage_ns = 30'000'000'000;
  /// The pose the robot starts from (normally the reference's first pose).
  kinematics::Pose2 initial_pose;
  /// When set, the age of each fresh frame at the cycle that takes it (the cycle's wake-up
  /// minus the host time the board sampled it, board_sample_host_ns): its way over the line
  /// and its wait in the host, which the sensor-released cycle removes and the timer cycle
  /// adds up to a period of. Recorded by the control thread only (real-time safe).
  rt::LatencyHistogram* frame_age = nullptr;
  /// When set, the predictor's latency (controller.prediction.latency_s: auto), which the
  /// main thread changes when it has measured the command latency (PredictionLatency): read
  /// with one relaxed load a period. Null: the latency stays as configured.
  const std::atomic<double>* prediction_latency_s = nullptr;
  /// Operator commands from the DDS side (null: none) and the answers back to the telemetry
  /// thread (null: not reported); the deadman's timeout (run.operator_heartbeat_s, 0: off).
  rt::SpscQueue<OperatorCommand>* operator_commands = nullptr;
  rt::SpscQueue<CommandOutcome>* operator_outcomes = nullptr;
  std::int64_t operator_heartbeat_ns = 0;
  /// What an unauthenticated sender may command (run.unsecured_commands, operator_gate.hpp).
  UnsecuredCommands unsecured_commands = UnsecuredCommands::kStopOnly;
  /// The rest before the motion (estimator.rest_s): the wheels held at zero, each frame folded
  /// into the estimate, so that the filter learns the gyro's bias; the reference starts after.
  std::int64_t rest_ns = 0;
};

class ControlCycle {
 public:
  ControlCycle(loop::TrackingStep& tracking, rt::SpscQueue<SensorSample>& sensors,
               rt::SpscQueue<hal::WheelCommand>& commands, rt::SpscQueue<StateSample>& telemetry,
               const ControlCycleConfig& config) noexcept;

  /// One period. Returns false when the run is over (completed, stopped or faulted); the
  /// last command it pushed is then zero. Real-time safe.
  bool operator()(const rt::CycleInfo& info) noexcept;

  /// Any thread: ask for a safe stop at the next period. Real-time safe.
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_relaxed); }

  [[nodiscard]] RunState state() const noexcept { return state_.load(std::memory_order_acquire); }
  [[nodiscard]] Fault fault() const noexcept { return fault_.load(std::memory_order_acquire); }
  [[nodiscard]] bool stopped_by_request() const noexcept { return stopped_by_request_; }
  /// The run ended on an operator's stop command (stopped_by_request() is then true too).
  [[nodiscard]] bool stopped_by_operator() const noexcept { return gate_.stop_requested(); }
  [[nodiscard]] OperatorMode operator_mode() const noexcept {
    return operator_mode_.load(std::memory_order_relaxed);
  }
  /// Seconds along the trajectory at the last period.
  [[nodiscard]] double trajectory_time_s() const noexcept {
    return t_s_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t commands_dropped() const noexcept { return commands_.drops(); }
  [[nodiscard]] std::uint64_t samples_dropped() const noexcept { return telemetry_.drops(); }
  /// Link losses so far (each one commanded zero); recovered ones are counted too.
  [[nodiscard]] std::uint64_t link_faults() const noexcept {
    return link_faults_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t periods_without_frame() const noexcept {
    return periods_without_frame_.load(std::memory_order_relaxed);
  }
  /// Trajectory time at which the estimate was lost (Fault::kEstimateLost), else negative.
  [[nodiscard]] double estimate_lost_at_s() const noexcept {
    return estimate_lost_at_s_.load(std::memory_order_relaxed);
  }
  /// Periods whose command was scaled down because the newest frame was late.
  [[nodiscard]] std::uint64_t ramped_periods() const noexcept {
    return ramped_periods_.load(std::memory_order_relaxed);
  }

  /// The factor (0..1) the wheel command is scaled by when the newest frame is `age_ns`
  /// old on the board's clock: 1 up to half of link.degraded_after_ns, 0 from
  /// link.degraded_after_ns on, linear between. Real-time safe.
  [[nodiscard]] static double command_scale(std::int64_t age_ns,
                                            const ControlCycleConfig& c) noexcept;

 private:
  /// The newest frame's age at `now_ns`, on the board's clock (board_sample_host_ns).
  [[nodiscard]] std::int64_t frame_age_ns(std::int64_t now_ns) const noexcept;
  /// `from_report`: the command was computed from the newest frame (its receive time, and
  /// its validity until that report is link.degraded_after_ns old, go with it).
  void send(const kinematics::WheelSpeeds& w, std::int64_t now_ns,
            bool from_report = false) noexcept;
  /// Ends the run in the period `info`: zero command, and the final sample, of that period
  /// (`sampled`: this period already made its sample, which the final one repeats).
  void finish(RunState state, Fault fault, const rt::CycleInfo& info,
              bool sampled = false) noexcept;
  /// The sample of a period that does not control (a hold, or the end of a run): zero
  /// command, the robot as the newest frame measured it (folded into the estimate when it is
  /// fresh), against the reference where it is held. Becomes last_sample_; not pushed.
  StateSample resting_sample(const rt::CycleInfo& info, hal::LinkHealth link, RunState state,
                             Fault fault) noexcept;
  void push_holding_sample(const rt::CycleInfo& info, hal::LinkHealth link) noexcept;

  // The period, step by step (operator() calls them in this order). Every step is real-time
  // safe: no allocation, no lock, no log, no system call; queues only by try_push/try_pop.
  // A step that can end the period says what comes next.
  enum class Next {
    kControl,  ///< go on to the next step
    kWait,     ///< this period is over, the run goes on (operator() returns true)
    kEnd,      ///< the run is over, its final zero command and sample pushed (returns false)
  };
  /// Newest frame: pops the newest sensor sample into sample_ (the older ones are dropped),
  /// notes the first period's time and records the frame's age. Returns whether it is fresh.
  /// Real-time safe (pop_latest, a histogram bucket).
  bool take_newest_frame(const rt::CycleInfo& info) noexcept;
  /// An operator's stop (ddmr ctl stop, taken by take_operator_commands) becomes the run's
  /// stop request. Real-time safe (one relaxed store).
  void take_operator_stop() noexcept;
  /// The start and the ends a period can find before it looks at the link: waits for the
  /// first frame (kWait; a fault after start_timeout_ns), starts the tracking on it; ends the
  /// run on a stop request, a broken odometry epoch, a refused board or a motor fault (kEnd).
  /// Counts a period without a fresh frame. Real-time safe (TrackingStep::start is noexcept
  /// and allocates nothing).
  Next start_or_end(const rt::CycleInfo& info, bool fresh) noexcept;
  /// Link health: judges the link from the newest frame's age (the one place it is judged,
  /// into `link`); a lost link holds the run (zero command, a holding sample: kWait) until
  /// frames flow again, when the tracking resumes bumplessly, or max_outage_ns, when the run
  /// ends (kEnd). Real-time safe.
  Next judge_link(const rt::CycleInfo& info, bool fresh, hal::LinkHealth& link) noexcept;
  /// The operator's pause or e-stop: holds this period (zero command, a resting sample) and
  /// returns true; resumes the tracking bumplessly on the first period after one. Real-time
  /// safe.
  bool held_for_operator(const rt::CycleInfo& info, hal::LinkHealth link) noexcept;
  /// Reference: the trajectory time of this period, the time lost to outages, holds and late
  /// frames (kDegraded) taken out; published for trajectory_time_s(). Real-time safe.
  double reference_time(const rt::CycleInfo& info, hal::LinkHealth link) noexcept;
  /// Estimate and control: one TrackingStep (the estimate from the frame, the reference
  /// sample at t, the controller, the inverse kinematics and the wheel limits, in that call),
  /// then the command ramped down by command_scale() when the frame is late. Real-time safe
  /// (a table lookup and arithmetic; TrackingStep allocates nothing).
  loop::TrackingResult control(const rt::CycleInfo& info, double t) noexcept;
  /// Telemetry sample: this period's StateSample (the ground truth against the reference of
  /// the instant it was taken, when the backend has it) becomes last_sample_ and is pushed;
  /// a full queue is a counted drop. Real-time safe (try_push of a fixed-size value).
  void push_tracking_sample(const rt::CycleInfo& info, double t, const loop::TrackingResult& r,
                            hal::LinkHealth link) noexcept;
  // control_cycle_operator.cpp
  void take_operator_commands(const rt::CycleInfo& info) noexcept;
  void hold_for_operator(const rt::CycleInfo& info, hal::LinkHealth link) noexcept;

  loop::TrackingStep& tracking_;
  rt::SpscQueue<SensorSample>& sensors_;
  rt::SpscQueue<hal::WheelCommand>& commands_;
  rt::SpscQueue<StateSample>& telemetry_;
  ControlCycleConfig config_;

  SensorSample sample_{};      ///< the newest; the truth in it only reaches the log
  bool fresh_ = false;         ///< sample_ arrived in this period (not yet in the estimate)
  StateSample last_sample_{};  ///< the last one pushed
  bool have_frame_ = false;
  std::int64_t first_cycle_ns_ = 0;
  std::int64_t start_ns_ = 0;
  std::uint32_t command_sequence_ = 0;
  std::atomic<bool> stop_requested_{false};
  bool stopped_by_request_ = false;
  std::atomic<RunState> state_{RunState::kWaitingForSensor};
  std::atomic<Fault> fault_{Fault::kNone};
  std::atomic<double> t_s_{0.0};
  std::atomic<std::uint64_t> periods_without_frame_{0};
  std::atomic<std::uint64_t> link_faults_{0};
  std::int64_t outage_start_ns_ = 0;
  std::int64_t paused_ns_ = 0;  ///< reference time lost to outages
  std::uint32_t odometry_epoch_ = 0;
  std::atomic<double> estimate_lost_at_s_{-1.0};
  std::atomic<std::uint64_t> ramped_periods_{0};
  OperatorGate gate_;
  bool operator_held_ = false;  ///< the last period held for the operator
  std::atomic<OperatorMode> operator_mode_{OperatorMode::kNormal};
};

}  // namespace ddmr::runtime
