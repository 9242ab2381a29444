#pragma once

// The cost `ddmr tune` minimises: a weighted sum of the maximum and RMS position error,
// the maximum heading error, the share of wheel-saturated periods and the control effort,
// averaged over a set of perturbed plants (seed, motor time constant, wheel radius, IMU
// drift), so that the coefficients are robust rather than fitted to one run. Evaluations of
// the set run in parallel, and the sum is taken in a fixed order: deterministic.

#include <vector>

#include "ddmr/control/controller_config.hpp"
#include "ddmr/runlog/run_metrics.hpp"
#include "ddmr/scenario/scenario.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::tune {

struct Perturbation {
  std::uint64_t seed = 1;
  double motor_time_constant_scale = 1.0;
  double wheel_radius_scale = 1.0;
  double imu_drift_scale = 1.0;
};

/// Six plants: nominal, motor time constant +-30 %, wheel radius +-2 %, IMU drift x3 and
/// reversed, on seeds first_seed .. first_seed + 5.
[[nodiscard]] std::vector<Perturbation> perturbation_set(std::uint64_t first_seed);

/// Cost weights, each term normalised by a scale a good controller reaches.
struct CostWeights {
  double e_max_per_m = 1.0 / 0.005;        ///< 5 mm max error costs 1
  double e_rms_per_m = 1.0 / 0.002;        ///< 2 mm RMS costs 1
  double heading_per_rad = 1.0 / 0.05;     ///< 2.9 deg costs 1
  double saturation = 2.0;                 ///< all periods saturated costs 2
  double effort_per_rad_s2 = 1.0 / 200.0;  ///< 200 rad/s^2 RMS command rate costs 1
};

[[nodiscard]] double cost_of(const runlog::RunSummary& s, const CostWeights& w = {});

struct Evaluation {
  double cost = 0.0;                     ///< mean over the set
  std::vector<runlog::RunSummary> runs;  ///< one per perturbation
};

class TuningObjective {
 public:
  /// `base` gives the robot, trajectory, profile, plant and rate; its curve and reference
  /// are built once. `threads` >= 1 evaluations run at once.
  TuningObjective(const scenario::Scenario& base, std::vector<Perturbation> set, int threads);

  [[nodiscard]] Evaluation evaluate(const control::ControllerConfig& controller) const;
  [[nodiscard]] const std::vector<Perturbation>& perturbations() const noexcept { return set_; }

 private:
  scenario::Scenario base_;
  trajectory::NurbsCurve curve_;
  trajectory::ReferenceTable reference_;
  std::vector<Perturbation> set_;
  int threads_;
};

}  // namespace ddmr::tune
