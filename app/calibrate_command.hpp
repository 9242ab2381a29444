#pragma once

#include <CLI/CLI.hpp>

namespace ddmr::app {

/// `ddmr calibrate`: registers the subcommand; the callback sets `exit_code`.
void add_calibrate_command(CLI::App& app, int& exit_code);

}  // namespace ddmr::app
