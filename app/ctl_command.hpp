#pragma once

#include <CLI/CLI.hpp>

namespace ddmr::app {

/// `ddmr ctl [--robot ID] pause|resume|stop|estop|reset|heartbeat`: an operator's command to
/// a running robot, acknowledged on its events topic (docs/security.md).
void add_ctl_command(CLI::App& app, int& exit_code);

}  // namespace ddmr::app
