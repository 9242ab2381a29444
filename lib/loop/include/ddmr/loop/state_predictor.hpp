#pragma once

// Latency compensation: the state the robot will be in when the command computed now takes
// effect. A command reaches the motors `latency_s` after it is computed; every command sent
// before now is still acting until then, and is known. The predictor rolls the measured pose
// forward through those commands in flight, with the motors' first-order lag behind them, to
// t + latency_s, and the controller acts on that pose against the reference at that instant:
// a Smith-predictor-like step with the motor model inside. Beyond t + latency_s the command
// that acts is the one being computed, so the prediction stops there (holding the previous
// command beyond it feeds the controller's own output back within a period and makes the
// loop ring); the motor's lag after it is met by taking the desired twist
// motor_time_constant_s further ahead (a feed-forward lead). Fixed-size history, no heap:
// real-time safe after construction.

#include <array>
#include <cstddef>

#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/kinematics/pose.hpp"

namespace ddmr::loop {

/// YAML: controller.prediction. Both zero (the default) turns prediction off.
struct PredictionConfig {
  /// From the moment a command is computed to the moment the motor controller takes it:
  /// the command latency of the link and board (plant.command_latency_steps periods in
  /// `ddmr sim`), 0..0.5 s.
  double latency_s = 0.0;
  /// The wheel motors' first-order time constant, 0..1 s.
  double motor_time_constant_s = 0.0;

  [[nodiscard]] bool enabled() const noexcept {
    return latency_s > 0.0 || motor_time_constant_s > 0.0;
  }
  /// How far ahead the pose is predicted and the desired pose taken: the latency.
  [[nodiscard]] double horizon_s() const noexcept { return latency_s; }
  /// How far ahead the desired twist is taken: the latency plus the motor's time constant.
  [[nodiscard]] double twist_lead_s() const noexcept { return latency_s + motor_time_constant_s; }
};

class StatePredictor {
 public:
  /// Commands kept: enough for the longest latency at the highest rate this is used at
  /// (0.5 s at 100 Hz, 60 ms at 1 kHz); an older command than the oldest kept is taken as
  /// the oldest kept.
  static constexpr std::size_t kHistory = 64;
  /// The roll-forward is exact for the wheel speeds (first order, piecewise-constant input,
  /// split where a command takes over) and integrates the pose in arcs of at most
  /// kSubstep_s; at most kMaxSubsteps of them bound its cost (0.5 s of horizon).
  static constexpr double kSubstep_s = 0.002;
  static constexpr int kMaxSubsteps = 320;

  StatePredictor(const kinematics::DiffDriveGeometry& geometry,
                 const PredictionConfig& config) noexcept
      : geometry_(geometry), config_(config) {}

  /// Forget every command (start, or the restart after an outage, when the motors were
  /// stopped). Real-time safe.
  void reset() noexcept {
    size_ = 0;
    wrapped_ = false;
  }

  /// `command` was sent at t_s (t_s not before the previous one's). Real-time safe.
  void record(double t_s, const kinematics::WheelSpeeds& command) noexcept;

  /// The pose at t_s + horizon_s(), from `pose` and the wheels' `measured` speeds at t_s,
  /// driven by the recorded commands (each acting latency_s after it was sent, until the
  /// next takes over) through the motor lag. With no latency, `pose`.
  /// Real-time safe.
  [[nodiscard]] kinematics::Pose2 predict(double t_s, const kinematics::Pose2& pose,
                                          const kinematics::WheelSpeeds& measured) const noexcept;

  [[nodiscard]] const PredictionConfig& config() const noexcept { return config_; }
  /// The latency from now on (`ddmr run`'s measured one, latency_s: auto); the commands kept
  /// are then taken to act that long after they were sent. Real-time safe.
  void set_latency_s(double latency_s) noexcept { config_.latency_s = latency_s; }

 private:
  struct Sent {
    double t_s = 0.0;
    kinematics::WheelSpeeds command;
  };
  /// The i-th oldest kept command, 0 <= i < size_.
  [[nodiscard]] const Sent& at(std::size_t i) const noexcept {
    return history_[(head_ + kHistory - size_ + i) % kHistory];
  }

  kinematics::DiffDriveGeometry geometry_;
  PredictionConfig config_;
  std::array<Sent, kHistory> history_{};
  std::size_t head_ = 0;  ///< where the next command goes
  std::size_t size_ = 0;
  bool wrapped_ = false;  ///< older commands than the oldest kept were overwritten
};

}  // namespace ddmr::loop
