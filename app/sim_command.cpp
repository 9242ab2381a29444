#include "sim_command.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "ddmr/sim/simulation.hpp"
#include "ddmr/text/untrusted_text.hpp"
#include "exit_codes.hpp"
#include "mcap_output.hpp"
#include "output_claim.hpp"
#include "report_runner.hpp"
#include "scenario_overrides.hpp"

namespace ddmr::app {
namespace {

struct SimOptions {
  ScenarioOverrides scenario;
  std::string csv_path;
  std::string summary_json_path;
  std::string mcap_path;
  std::string report_dir;
  bool quiet = false;
};

int run_sim(SimOptions opt) {
  if (!opt.report_dir.empty() && opt.csv_path.empty()) {
    std::filesystem::create_directories(opt.report_dir);
    opt.csv_path = opt.report_dir + "/run.csv";
  }
  const scenario::Scenario scenario = opt.scenario.load();
  // Both outputs claimed before the run: a path that cannot be written ends it now.
  const OutputClaim csv_claim("--csv", opt.csv_path);
  const OutputClaim json_claim("--summary-json", opt.summary_json_path);
  const OutputClaim mcap_claim("--mcap", opt.mcap_path);
  const std::unique_ptr<recording::McapRecorder> mcap = open_mcap(opt.mcap_path, scenario, false);
  std::ofstream csv;
  if (!opt.csv_path.empty()) {
    csv.open(opt.csv_path);
    if (!csv) {
      std::cerr << "ddmr sim: cannot write " << escaped_text(opt.csv_path) << "\n";
      return kExitRuntime;
    }
    csv << runlog::csv_header() << '\n';
  }
  std::function<void(const runlog::StepRecord&)> on_step;
  if (csv.is_open() || mcap) {
    // Single-threaded: the recording is written by the simulation's loop, row by row.
    on_step = [&csv, &mcap](const runlog::StepRecord& r) {
      if (csv.is_open()) {
        runlog::write_csv_row(csv, r);
        csv << '\n';
      }
      if (mcap) {
        mcap->record_step(r);
      }
    };
  }
  const sim::SimulationResult result = sim::run_simulation(scenario, on_step);
  for (const auto& w : result.warnings) {
    std::cerr << "ddmr sim: warning: " << escaped_text(opt.scenario.config_path) << ": "
              << escaped_text(w) << "\n";
  }
  if (csv.is_open()) {
    csv.close();
    if (!csv) {
      std::cerr << "ddmr sim: error writing " << escaped_text(opt.csv_path) << "\n";
      return kExitRuntime;
    }
  }
  if (!close_mcap(mcap.get(), "ddmr sim")) {
    return kExitRuntime;
  }
  if (!opt.quiet) {
    runlog::print_summary(std::cout, result.summary);
  }
  if (!opt.summary_json_path.empty()) {
    std::ofstream json(opt.summary_json_path);
    runlog::write_summary_json(json, result.summary);
    errno = 0;
    json.close();  // the write error of a full disk shows only when the buffer goes out
    if (!json) {
      std::cerr << "ddmr sim: error writing " << escaped_text(opt.summary_json_path)
                << (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()) << "\n";
      return kExitRuntime;
    }
  }
  if (!opt.report_dir.empty()) {
    if (run_report(opt.csv_path, opt.report_dir, "ddmr sim: " + opt.scenario.config_path) != 0) {
      std::cerr << "ddmr sim: the report failed\n";
      return kExitRuntime;
    }
  }
  if (const estimation::EstimateHealth& h = result.summary.estimate_health;
      h.level == estimation::EstimateLevel::kLost) {
    // As `ddmr run` would: the run stopped where its estimate could no longer be steered from.
    std::cerr << "ddmr sim: estimate lost at t = " << h.since_s
              << " s: " << estimation::reason_text(h.reason) << "\n";
    return kExitRuntime;
  }
  return kExitOk;
}

}  // namespace

void add_sim_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sim", "Offline simulation: deterministic, single-threaded, faster than real time");
  opt->scenario.add_to(*cmd, true);
  cmd->add_option("--csv", opt->csv_path, "Write one row per control step");
  cmd->add_option("--summary-json", opt->summary_json_path, "Write the summary as JSON");
  cmd->add_option(
      "--mcap", opt->mcap_path,
      "Record the run as MCAP: the run log and the Foxglove channels (docs/foxglove.md)");
  cmd->add_flag("--quiet", opt->quiet, "Do not print the summary");
  cmd->add_option("--report", opt->report_dir, "Also write the figures and summary.md here");
  cmd->callback(
      [opt, &exit_code] { exit_code = guarded("ddmr sim", [&] { return run_sim(*opt); }); });
}

}  // namespace ddmr::app
