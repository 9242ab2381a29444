#include "ddmr/tune/tuner.hpp"

#include <algorithm>
#include <nlopt.hpp>
#include <random>

namespace ddmr::tune {
namespace {

struct Search {
  const ParameterSpace* space = nullptr;
  const TuningObjective* objective = nullptr;
  const std::function<void(int, double, double)>* progress = nullptr;
  int evaluations = 0;
  int budget = 0;
  double best_cost = 1e300;
  std::vector<double> best_x;
};

double objective_fn(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* s = static_cast<Search*>(data);
  std::vector<double> point(x, x + n);
  const double cost = s->objective->evaluate(s->space->apply(point)).cost;
  ++s->evaluations;
  if (cost < s->best_cost) {
    s->best_cost = cost;
    s->best_x = point;
  }
  if (*s->progress) {
    (*s->progress)(s->evaluations, cost, s->best_cost);
  }
  if (s->evaluations >= s->budget) {
    throw nlopt::forced_stop();
  }
  return cost;
}

}  // namespace

TuneResult tune(const ParameterSpace& space, const TuningObjective& objective,
                const TuneOptions& options,
                const std::function<void(int, double, double)>& progress) {
  const std::size_t n = space.size();
  const std::vector<double> lo = space.lower_bounds();
  const std::vector<double> hi = space.upper_bounds();
  Search search;
  search.space = &space;
  search.objective = &objective;
  search.progress = &progress;
  search.budget = std::max(options.budget, 1);

  TuneResult result;
  const std::vector<double> x0 = space.start_point();
  result.start_values = space.values(x0);
  result.start_cost = objective.evaluate(space.apply(x0)).cost;
  search.best_cost = result.start_cost;
  search.best_x = x0;

  std::mt19937_64 rng(options.seed);
  const int starts = std::max(options.starts, 1);
  // At least `starts` starts; when a search converges early, its unused budget goes to more
  // random restarts (at most 100 in all).
  for (int k = 0; k < 100 && search.evaluations < search.budget; ++k) {
    std::vector<double> x = x0;
    if (k > 0) {
      // A random start around the best so far: +-1 decade per coordinate, within bounds.
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = std::clamp(search.best_x[i] + u(rng), lo[i], hi[i]);
      }
    }
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective_fn, &search);
    const int remaining = search.budget - search.evaluations;
    opt.set_maxeval(std::max(1, k < starts ? remaining / (starts - k) : remaining));
    opt.set_initial_step(0.3);  // a factor of two in every coefficient
    opt.set_xtol_rel(1e-4);
    double f = 0.0;
    try {
      (void)opt.optimize(x, f);
    } catch (const std::exception&) {
      // forced_stop (budget), roundoff_limited: the best point is already recorded.
    }
  }
  result.best_cost = search.best_cost;
  result.best_values = space.values(search.best_x);
  result.best = space.apply(search.best_x);
  result.evaluations = search.evaluations + 1;
  return result;
}

}  // namespace ddmr::tune
