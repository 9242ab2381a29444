#include "ddmr/tune/tuning_objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <thread>

#include "ddmr/scenario/scenario_builder.hpp"
#include "ddmr/sim/simulation.hpp"

namespace ddmr::tune {
namespace {

trajectory::NurbsCurve curve_of(const scenario::Scenario& s) {
  std::vector<std::string> warnings;
  return scenario::build_curve(s.trajectory, warnings);
}

}  // namespace

double cost_of(const runlog::RunSummary& s, bool starts_off_path, const CostWeights& w) {
  const double saturated =
      s.steps > 0 ? static_cast<double>(s.saturated_steps) / static_cast<double>(s.steps) : 0.0;
  const double e_max = starts_off_path ? s.e_max_estimate_settled_m : s.e_max_estimate_m;
  const double heading =
      starts_off_path ? s.heading_err_max_estimate_settled_rad : s.heading_err_max_estimate_rad;
  const double c = w.e_max_per_m * e_max + w.e_rms_per_m * s.e_rms_estimate_m +
                   w.heading_per_rad * heading + w.saturation * saturated +
                   w.effort_per_rad_s2 * s.command_rate_rms_rad_s2;
  return std::isfinite(c) ? c : 1e9;  // a run that blew up is the worst there is
}

TuningObjective::TuningObjective(const scenario::Scenario& base, std::vector<TuningCase> set,
                                 int threads, Aggregate aggregate)
    : base_(base),
      curve_(curve_of(base)),
      reference_(scenario::build_reference(curve_, base.profile, base.robot)),
      set_(std::move(set)),
      threads_(std::max(1, threads)),
      aggregate_(aggregate) {
  base_.sim.contour_error = false;  // not in the cost; saves a projection per step
}

Evaluation TuningObjective::evaluate(const control::ControllerConfig& controller) const {
  Evaluation out;
  out.runs.resize(set_.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < set_.size(); i = next++) {
      scenario::Scenario s = apply_case(base_, set_[i]);
      s.controller = controller;
      out.runs[i] = sim::run_simulation(s, curve_, reference_);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads_; ++t) {
    pool.emplace_back(worker);
  }
  worker();
  for (auto& t : pool) {
    t.join();
  }
  out.costs.resize(set_.size());
  for (std::size_t i = 0; i < set_.size(); ++i) {
    out.costs[i] = cost_of(out.runs[i], set_[i].starts_off_path());
  }
  std::vector<double> sorted = out.costs;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  out.worst_cost = sorted.empty() ? 0.0 : sorted.front();
  // Largest first: the same order, so the same sums, every time.
  const auto mean_of_largest = [&sorted](std::size_t n) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sum += sorted[i];
    }
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
  };
  const double mean = mean_of_largest(sorted.size());
  out.cost = aggregate_ == Aggregate::kWorstQuarter
                 ? 0.5 * mean + 0.5 * mean_of_largest(std::max<std::size_t>(
                                          1, std::min(sorted.size(), (sorted.size() + 3) / 4)))
                 : mean;
  // Nominal motor and speed: the bound is the tuned robot's own.
  out.stability = control::check_stability(controller, base_.profile.limits.v_max_m_s,
                                           base_.realistic.motor_time_constant_s);
  const CostWeights w;
  if (out.stability.known && !out.stability.stable) {
    out.stability_penalty = w.stability;
  } else if (!out.stability.within_bound()) {
    out.stability_penalty =
        w.stability * (1.0 - out.stability.delay_margin_s / control::kRequiredDelay_s);
  }
  out.cost += out.stability_penalty;
  return out;
}

}  // namespace ddmr::tune
