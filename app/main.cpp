// ddmr: trajectory-tracking controller for a differential-drive mobile robot.

#include <CLI/CLI.hpp>

#include "calibrate_command.hpp"
#include "ctl_command.hpp"
#include "exit_codes.hpp"
#include "keys_command.hpp"
#include "monitor_command.hpp"
#include "path_command.hpp"
#include "report_command.hpp"
#include "run_command.hpp"
#include "sim_command.hpp"
#include "tune_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ddmr: real-time trajectory-tracking controller for a differential-drive robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ddmr 0.1.0");
  // CLI11's errors echo the arguments (a value pasted from anywhere): escaped, then its hint.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return ddmr::app::escaped_text(e.what()) + "\nRun with --help for more information.\n";
  });
  int exit_code = ddmr::app::kExitOk;
  ddmr::app::add_sim_command(app, exit_code);
  ddmr::app::add_path_command(app, exit_code);
  ddmr::app::add_run_command(app, exit_code);
  ddmr::app::add_monitor_command(app, exit_code);
  ddmr::app::add_ctl_command(app, exit_code);
  ddmr::app::add_keys_command(app, exit_code);
  ddmr::app::add_tune_command(app, exit_code);
  ddmr::app::add_report_command(app, exit_code);
  ddmr::app::add_calibrate_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : ddmr::app::kExitConfig;
  }
  return exit_code;
}
