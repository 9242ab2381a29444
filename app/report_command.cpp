#include "report_command.hpp"

#include <iostream>
#include <memory>

#include "exit_codes.hpp"
#include "report_runner.hpp"

namespace ddmr::app {

void add_report_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string csv;
    std::string out;
    std::string title;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "report", "The paper's figures (PNG) and summary.md from a run log of sim or run");
  cmd->add_option("csv", opt->csv, "The run log (ddmr sim --csv, ddmr run --csv)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output directory")->required();
  cmd->add_option("--title", opt->title, "Title of the figures");
  cmd->callback([opt, &exit_code] {
    const int rc = run_report(opt->csv, opt->out, opt->title);
    if (rc == 127) {
      std::cerr << "ddmr report: cannot run /usr/bin/python3 " << report_script_path()
                << " (install python3-matplotlib: scripts/install-deps)\n";
    }
    exit_code = rc == 0 ? kExitOk : kExitRuntime;
  });
}

}  // namespace ddmr::app
