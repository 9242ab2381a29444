#include "report_command.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "ddmr/recording/mcap_to_csv.hpp"
#include "exit_codes.hpp"
#include "report_runner.hpp"

namespace ddmr::app {
namespace {

/// The run log to report: `input` itself, or for an MCAP recording its run log converted to
/// OUT/run.csv (its warnings, such as a cut file's, on stderr). Throws RecordingError.
std::string run_log_of(const std::string& input, const std::string& out_dir) {
  if (!recording::is_mcap_file(input)) {
    return input;
  }
  std::filesystem::create_directories(out_dir);
  const std::string csv_path = out_dir + "/run.csv";
  std::ofstream csv(csv_path);
  if (!csv) {
    throw recording::RecordingError("cannot write " + csv_path);
  }
  const recording::CsvConversion c = recording::mcap_to_csv(input, csv);
  csv.close();
  if (!csv) {
    throw recording::RecordingError("error writing " + csv_path);
  }
  for (const std::string& w : c.warnings) {
    std::cerr << "ddmr report: warning: " << escaped_text(w) << "\n";
  }
  std::cerr << "ddmr report: " << escaped_text(input) << ": " << c.rows
            << " rows of its run log, in " << escaped_text(csv_path) << "\n";
  return csv_path;
}

}  // namespace

void add_report_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string csv;
    std::string out;
    std::string title;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "report", "The paper's figures (PNG) and summary.md from a run log of sim or run");
  cmd->add_option("csv", opt->csv,
                  "The run log (ddmr sim --csv, ddmr run --csv) or a recording (--mcap)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output directory")->required();
  cmd->add_option("--title", opt->title, "Title of the figures");
  cmd->callback([opt, &exit_code] {
    std::string csv;
    try {
      csv = run_log_of(opt->csv, opt->out);
    } catch (const std::exception& e) {
      std::cerr << "ddmr report: " << escaped_text(e.what()) << "\n";
      exit_code = kExitRuntime;
      return;
    }
    const std::string title =
        opt->title.empty() ? std::filesystem::path(opt->csv).filename().string() : opt->title;
    const int rc = run_report(csv, opt->out, title);
    if (rc == 127) {
      std::cerr << "ddmr report: cannot run /usr/bin/python3 " << report_script_path()
                << " (install python3-matplotlib: scripts/install-deps)\n";
    }
    exit_code = rc == 0 ? kExitOk : kExitRuntime;
  });
}

}  // namespace ddmr::app
