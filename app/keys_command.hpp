#pragma once

#include <CLI/CLI.hpp>

namespace ddmr::app {

/// `ddmr keys create` and `ddmr keys enclave NAME --role robot --robot-id ID|monitor|operator
/// [--robots A,B]`: the DDS Security keystore (docs/security.md).
void add_keys_command(CLI::App& app, int& exit_code);

}  // namespace ddmr::app
