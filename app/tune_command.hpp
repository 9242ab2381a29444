#pragma once

#include <CLI/CLI.hpp>

namespace ddmr::app {

/// `ddmr tune`: registers the subcommand; the callback sets `exit_code`.
void add_tune_command(CLI::App& app, int& exit_code);

}  // namespace ddmr::app
