#pragma once

#include <CLI/CLI.hpp>

namespace ddmr::app {

/// `ddmr report RUN.csv --out DIR`: registers the subcommand; the callback sets `exit_code`.
void add_report_command(CLI::App& app, int& exit_code);

}  // namespace ddmr::app
