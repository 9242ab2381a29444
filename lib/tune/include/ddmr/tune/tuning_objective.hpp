#pragma once

// The cost `ddmr tune` minimises: per run a weighted sum of the maximum and RMS position
// error, the maximum heading error, the share of wheel-saturated periods and the control
// effort; over a set of simulated robots (tuning_case.hpp) either the mean or, for the
// robust set, half the mean plus half the mean of the worst quarter (a high quantile: the
// worst cases weigh most, the average of several keeps the search smooth, and the mean keeps
// the typical robot from being given up for the tail). Evaluations of the set run in parallel,
// and the sum is taken in a fixed order: deterministic.

#include <vector>

#include "ddmr/control/controller_config.hpp"
#include "ddmr/control/stability_bound.hpp"
#include "ddmr/runlog/run_metrics.hpp"
#include "ddmr/scenario/scenario.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"
#include "ddmr/tune/tuning_case.hpp"

namespace ddmr::tune {

/// Cost weights, each term normalised by a scale a good controller reaches.
struct CostWeights {
  double e_max_per_m = 1.0 / 0.005;     ///< 5 mm max error costs 1
  double e_rms_per_m = 1.0 / 0.002;     ///< 2 mm RMS costs 1
  double heading_per_rad = 1.0 / 0.05;  ///< 2.9 deg costs 1
  /// All periods saturated costs 20 (5 % of them cost 1): a saturated wheel bends the path
  /// (both wheels are scaled down together) and leaves no margin for the feedback.
  double saturation = 20.0;
  double effort_per_rad_s2 = 1.0 / 200.0;  ///< 200 rad/s^2 RMS command rate costs 1
  /// Outside the stability bound (control/stability_bound.hpp): 20 x the share of the
  /// required delay margin missing, 20 when unstable without delay. Large, so that tuned
  /// coefficients stay inside it; continuous, so that the search can walk back in.
  double stability = 20.0;
};

/// The errors costed are the estimate's (reference - estimate: what the controller answers
/// for; the estimator's own error, e.g. from a wrong wheel radius, is calibration's to fix,
/// and no gain changes it). A case that starts off the path is costed on its errors from
/// kSettledFrom_s on.
[[nodiscard]] double cost_of(const runlog::RunSummary& s, bool starts_off_path = false,
                             const CostWeights& w = {});

enum class Aggregate {
  kMean,  ///< the mean over the set
  /// Half the mean, half the mean of the worst ceil(n / 4) costs: the worst cases weigh
  /// most, and the typical robot is not given up for them.
  kWorstQuarter,
};

struct Evaluation {
  double cost = 0.0;                     ///< the aggregate over the set
  double worst_cost = 0.0;               ///< the largest single cost
  double stability_penalty = 0.0;        ///< included in cost
  control::StabilityCheck stability;     ///< of the coefficients evaluated
  std::vector<double> costs;             ///< one per case
  std::vector<runlog::RunSummary> runs;  ///< one per case
};

class TuningObjective {
 public:
  /// `base` gives the robot, trajectory, profile, plant and rate; its curve and reference
  /// are built once. `threads` >= 1 evaluations run at once.
  TuningObjective(const scenario::Scenario& base, std::vector<TuningCase> set, int threads,
                  Aggregate aggregate = Aggregate::kMean);

  [[nodiscard]] Evaluation evaluate(const control::ControllerConfig& controller) const;
  [[nodiscard]] const std::vector<TuningCase>& cases() const noexcept { return set_; }
  [[nodiscard]] Aggregate aggregate() const noexcept { return aggregate_; }

 private:
  scenario::Scenario base_;
  trajectory::NurbsCurve curve_;
  trajectory::ReferenceTable reference_;
  std::vector<TuningCase> set_;
  int threads_;
  Aggregate aggregate_;
};

}  // namespace ddmr::tune
