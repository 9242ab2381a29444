#include "ddmr/tune/tuning_objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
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

std::vector<Perturbation> perturbation_set(std::uint64_t first_seed) {
  return {{first_seed, 1.0, 1.0, 1.0},       {first_seed + 1, 1.3, 1.0, 1.0},
          {first_seed + 2, 0.7, 1.0, 1.0},   {first_seed + 3, 1.0, 1.02, 3.0},
          {first_seed + 4, 1.0, 0.98, -1.0}, {first_seed + 5, 1.3, 0.98, -3.0}};
}

double cost_of(const runlog::RunSummary& s, const CostWeights& w) {
  const double saturated =
      s.steps > 0 ? static_cast<double>(s.saturated_steps) / static_cast<double>(s.steps) : 0.0;
  const double c = w.e_max_per_m * s.e_max_m + w.e_rms_per_m * s.e_rms_m +
                   w.heading_per_rad * s.heading_err_max_rad + w.saturation * saturated +
                   w.effort_per_rad_s2 * s.command_rate_rms_rad_s2;
  return std::isfinite(c) ? c : 1e9;  // a run that blew up is the worst there is
}

TuningObjective::TuningObjective(const scenario::Scenario& base, std::vector<Perturbation> set,
                                 int threads)
    : base_(base),
      curve_(curve_of(base)),
      reference_(scenario::build_reference(curve_, base.profile, base.robot)),
      set_(std::move(set)),
      threads_(std::max(1, threads)) {
  base_.sim.contour_error = false;  // not in the cost; saves a projection per step
}

Evaluation TuningObjective::evaluate(const control::ControllerConfig& controller) const {
  Evaluation out;
  out.runs.resize(set_.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < set_.size(); i = next++) {
      scenario::Scenario s = base_;
      s.controller = controller;
      const Perturbation& p = set_[i];
      s.realistic.seed = p.seed;
      s.realistic.motor_time_constant_s *= p.motor_time_constant_scale;
      s.realistic.wheel_radius_scale_left *= p.wheel_radius_scale;
      s.realistic.wheel_radius_scale_right *= p.wheel_radius_scale;
      s.realistic.imu_yaw_drift_rad_s *= p.imu_drift_scale;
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
  double sum = 0.0;
  for (const auto& r : out.runs) {
    sum += cost_of(r);
  }
  out.cost = sum / static_cast<double>(out.runs.size());
  return out;
}

}  // namespace ddmr::tune
