#pragma once

// The search: NLopt's BOBYQA (bounded, derivative-free) on the log-coefficients, from the
// configured coefficients and then from seeded random starts around the best point so far,
// sharing one evaluation budget; a search that converges early leaves its budget to more
// restarts. Deterministic for a given seed.

#include <functional>
#include <string>
#include <vector>

#include "ddmr/tune/parameter_space.hpp"
#include "ddmr/tune/tuning_objective.hpp"

namespace ddmr::tune {

struct TuneOptions {
  int budget = 300;        ///< objective evaluations in all
  int starts = 3;          ///< the configured point plus starts-1 random ones
  std::uint64_t seed = 1;  ///< of the random starts
};

struct TuneResult {
  std::vector<double> start_values;
  std::vector<double> best_values;
  control::ControllerConfig best;
  double start_cost = 0.0;
  double best_cost = 0.0;
  int evaluations = 0;
};

/// `progress(evaluation, cost, best)` is called after every evaluation.
[[nodiscard]] TuneResult tune(const ParameterSpace& space, const TuningObjective& objective,
                              const TuneOptions& options,
                              const std::function<void(int, double, double)>& progress = {});

}  // namespace ddmr::tune
