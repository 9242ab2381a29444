#pragma once

// One simulated robot `ddmr tune` evaluates coefficients on: the base scenario with the
// plant, the rate and the start changed. The sets span what a real robot differs from its
// model by (docs/tuning.md, "The scenario set"), so that tuned coefficients are robust, not
// fitted to one run.

#include <cstdint>
#include <string>
#include <vector>

#include "ddmr/kinematics/pose.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::tune {

struct TuningCase {
  std::string name;  ///< what differs from the nominal robot, e.g. "motor lag 120 ms"
  std::uint64_t seed = 1;
  double motor_time_constant_s = 0.05;
  int command_latency_steps = 1;  ///< the plant's, in control periods
  double rate_hz = 100.0;
  kinematics::Pose2 start_offset;  ///< start pose minus the reference's first (world)
  double wheel_radius_scale_left = 1.0;
  double wheel_radius_scale_right = 1.0;
  double slip_std = 0.0;
  double imu_drift_scale = 1.0;
  double push_at_s = -1.0;  ///< a push (plant.push_*): < 0 none
  double push_lateral_m = 0.0;
  double push_turn_rad = 0.0;
  /// The controller is given the true pose (an outside position fix): a push slides the
  /// wheels, so odometry cannot see it.
  bool true_state = false;
  /// The case starts off the path: its position cost counts from
  /// runlog::RunSummary::kSettledFrom_s on (no controller removes 0.1 m at once).
  [[nodiscard]] bool starts_off_path() const noexcept {
    return start_offset.x_m != 0.0 || start_offset.y_m != 0.0 || start_offset.theta_rad != 0.0;
  }
};

/// `base` as the case describes it. The controller's latency compensation
/// (controller.prediction) keeps its configured latency in seconds when the plant's latency
/// differs (the mismatch is the test), and scales with the period when the rate differs (a
/// user configures it for the rate they run: the same number of periods).
[[nodiscard]] scenario::Scenario apply_case(const scenario::Scenario& base, const TuningCase& c);

/// The robust set, seeds first_seed.. (one per case): nominal; motor lag 30, 80, 120 ms;
/// latency 0 and 2 periods; 50 and 200 Hz; two start offsets up to 0.1 m and 10 deg; wheel
/// radius +-1 % (one wheel, and both opposite); slip noise 2 %; IMU drift x3; and two
/// combinations of the extremes. The nominal robot is the base scenario's plant.
[[nodiscard]] std::vector<TuningCase> robust_case_set(const scenario::Scenario& base,
                                                      std::uint64_t first_seed);

/// Large errors, for the question of docs/results.md "Where the gain schedule matters":
/// starts 0.1-0.3 m and 10-30 deg off the path, pushes of 0.1-0.2 m (and 20 deg) mid-run, and
/// one undisturbed run, all with the true state (so a push is seen).
[[nodiscard]] std::vector<TuningCase> disturbed_case_set(const scenario::Scenario& base,
                                                         std::uint64_t first_seed);

/// The six-plant set of earlier releases (seed, motor lag +-30 %, radius +-2 %, IMU drift),
/// nominal rate and latency, on the path: `ddmr tune --set nominal`.
[[nodiscard]] std::vector<TuningCase> nominal_case_set(const scenario::Scenario& base,
                                                       std::uint64_t first_seed);

}  // namespace ddmr::tune
