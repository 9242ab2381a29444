#include "tune_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <thread>

#include "ddmr/config/tuned_config_writer.hpp"
#include "ddmr/tune/tuner.hpp"
#include "exit_codes.hpp"
#include "scenario_overrides.hpp"

namespace ddmr::app {
namespace {

struct TuneCliOptions {
  ScenarioOverrides scenario;
  std::string out_path;
  int budget = 300;
  int starts = 3;
  int threads = 0;
  std::uint64_t search_seed = 1;
  std::uint64_t train_seed = 1;
  std::uint64_t validation_seed = 101;
  std::string set = "robust";
};

double mean(const tune::Evaluation& e, double runlog::RunSummary::*field) {
  double s = 0.0;
  for (const auto& r : e.runs)
    s += r.*field;
  return s / static_cast<double>(e.runs.size());
}
double worst(const tune::Evaluation& e, double runlog::RunSummary::*field) {
  double m = 0.0;
  for (const auto& r : e.runs)
    m = std::max(m, r.*field);
  return m;
}

int run_tune(TuneCliOptions opt) {
  if (opt.scenario.plant.empty()) {
    opt.scenario.plant = "realistic";
  }
  scenario::Scenario scenario = opt.scenario.load();
  const std::string kind = scenario.controller.kind;
  const tune::ParameterSpace space(kind, scenario.controller);
  const int threads =
      opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  const bool robust = opt.set != "nominal";
  const auto cases = [&](std::uint64_t seed) {
    if (opt.set == "disturbed") {
      return tune::disturbed_case_set(scenario, seed);
    }
    return robust ? tune::robust_case_set(scenario, seed) : tune::nominal_case_set(scenario, seed);
  };
  const tune::Aggregate aggregate =
      robust ? tune::Aggregate::kWorstQuarter : tune::Aggregate::kMean;
  const tune::TuningObjective train(scenario, cases(opt.train_seed), threads, aggregate);
  const tune::TuningObjective validate(scenario, cases(opt.validation_seed), threads, aggregate);
  std::printf(
      "tuning %s: %zu coefficients, budget %d evaluations x %zu simulated robots (%s set, "
      "cost: %s), %d threads, %s plant at %.0f Hz nominal\n",
      kind.c_str(), space.size(), opt.budget, train.cases().size(), opt.set.c_str(),
      robust ? "half the mean, half the mean of the worst quarter" : "mean", threads,
      opt.scenario.plant.c_str(), scenario.control_rate_hz);
  std::fflush(stdout);
  tune::TuneOptions to;
  to.budget = opt.budget;
  to.starts = opt.starts;
  to.seed = opt.search_seed;
  const tune::TuneResult r = tune::tune(space, train, to, [&](int n, double cost, double best) {
    if (n == 1 || n % 10 == 0 || n == opt.budget) {
      std::printf("  evaluation %4d/%d  cost %9.4f  best %9.4f\n", n, opt.budget, cost, best);
      std::fflush(stdout);
    }
  });

  // Before and after, on the training plants and on plants (seeds) never used in tuning.
  const tune::Evaluation train_before = train.evaluate(space.apply(space.start_point()));
  const tune::Evaluation train_after = train.evaluate(r.best);
  const tune::Evaluation val_before = validate.evaluate(space.apply(space.start_point()));
  const tune::Evaluation val_after = validate.evaluate(r.best);
  std::ostringstream table;
  table << "| coefficient | start | tuned |\n|---|---:|---:|\n";
  char line[256];
  for (std::size_t i = 0; i < space.size(); ++i) {
    std::snprintf(line, sizeof line, "| %s | %.6g | %.6g |\n", space.parameters()[i].name.c_str(),
                  r.start_values[i], r.best_values[i]);
    table << line;
  }
  table << "\n| | cost | worst case | worst truth e_max (mm) | mean truth e_rms (mm) | worst truth "
           "heading (deg) "
           "|\n|---|---:|---:|---:|---:|---:|\n";
  auto row = [&](const char* name, const tune::Evaluation& e) {
    std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.3f | %.3f | %.3f |\n", name, e.cost,
                  e.worst_cost, worst(e, &runlog::RunSummary::e_max_m) * 1e3,
                  mean(e, &runlog::RunSummary::e_rms_m) * 1e3,
                  worst(e, &runlog::RunSummary::heading_err_max_rad) * 180.0 / std::numbers::pi);
    table << line;
  };
  row("start, training set", train_before);
  row("tuned, training set", train_after);
  row("start, held-out seeds", val_before);
  row("tuned, held-out seeds", val_after);
  // Every case, tuned, on the held-out seeds: errors against the simulated ground truth; a
  // case that starts off the path is given from 5 s on (after the correction).
  table << "\nTuned, each held-out case. Costed: the errors of the estimate (reference - "
           "estimate, what the controller answers for); beside them the errors against the "
           "simulated robot's ground truth, which add the estimator's own (a wrong radius, "
           "slip). A case that starts off the path is costed from 5 s on.\n\n"
           "| case | cost | estimate e_max (mm) | estimate e_max after 5 s (mm) | truth e_max (mm) "
           "| truth e_max after 5 s (mm) | truth e_rms (mm) | truth heading max (deg) | "
           "saturated periods (%) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < validate.cases().size(); ++i) {
    const runlog::RunSummary& run = val_after.runs[i];
    std::snprintf(
        line, sizeof line, "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n",
        validate.cases()[i].name.c_str(), val_after.costs[i], run.e_max_estimate_m * 1e3,
        run.e_max_estimate_settled_m * 1e3, run.e_max_m * 1e3, run.e_max_settled_m * 1e3,
        run.e_rms_m * 1e3, run.heading_err_max_rad * 180.0 / std::numbers::pi,
        run.steps > 0
            ? 100.0 * static_cast<double>(run.saturated_steps) / static_cast<double>(run.steps)
            : 0.0);
    table << line;
  }
  const auto& st = train_after.stability;
  if (st.known) {
    std::snprintf(line, sizeof line,
                  "\nStability bound (docs/tuning.md): smallest delay margin %.1f ms at the %s "
                  "(bound %.0f ms): %s\n",
                  st.delay_margin_s * 1e3, st.where.c_str(), control::kRequiredDelay_s * 1e3,
                  st.within_bound() ? "kept" : "NOT kept");
    table << line;
  }
  std::printf("\n%s", table.str().c_str());
  std::printf("%d evaluations; cost %.4f -> %.4f\n", r.evaluations, r.start_cost, r.best_cost);

  if (!opt.out_path.empty()) {
    std::vector<std::pair<std::string, double>> values;
    for (std::size_t i = 0; i < space.size(); ++i) {
      values.emplace_back(space.parameters()[i].name, r.best_values[i]);
    }
    std::ostringstream header;
    header << "Written by: ddmr tune --config " << opt.scenario.config_path << " --controller "
           << kind << " --plant " << opt.scenario.plant << " --budget " << opt.budget
           << " --starts " << opt.starts << " --search-seed " << opt.search_seed << " --set "
           << opt.set << "\n"
           << "Cost " << r.start_cost << " -> " << r.best_cost << " over " << train.cases().size()
           << " simulated robots (docs/tuning.md).\n\n"
           << table.str();
    std::ofstream out(opt.out_path);
    out << config::tuned_config_yaml(opt.scenario.config_path, kind, values, opt.scenario.plant,
                                     scenario.control_rate_hz, header.str());
    if (!out) {
      std::cerr << "ddmr tune: cannot write " << escaped_text(opt.out_path) << "\n";
      return kExitRuntime;
    }
    std::printf("wrote %s\n", escaped_text(opt.out_path).c_str());
  }
  return kExitOk;
}

}  // namespace

void add_tune_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "Search the controller's coefficients on the simulator (NLopt BOBYQA)");
  opt->scenario.add_to(*cmd, true);
  cmd->add_option("--out", opt->out_path, "Write the config with the tuned coefficients");
  cmd->add_option("--budget", opt->budget, "Objective evaluations in all")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--starts", opt->starts, "Starting points (the configured one first)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--threads", opt->threads, "Parallel simulations (default: all cores)");
  cmd->add_option("--search-seed", opt->search_seed, "Seed of the random starts");
  cmd->add_option("--train-seed", opt->train_seed, "First plant seed of the training set");
  cmd->add_option("--validation-seed", opt->validation_seed,
                  "First plant seed of the held-out set");
  cmd->add_option("--set", opt->set,
                  "robust: 16 robots spanning lag, latency, rate, start offset, radius, slip "
                  "(worst-quarter cost); disturbed: 8 large-error runs (starts off the path, "
                  "pushes) on the true state; nominal: the 6 perturbed plants of earlier releases")
      ->check(CLI::IsMember({"robust", "disturbed", "nominal"}));
  cmd->callback(
      [opt, &exit_code] { exit_code = guarded("ddmr tune", [&] { return run_tune(*opt); }); });
}

}  // namespace ddmr::app
