#pragma once

// Command-line checks for the DDS options that `run`, `monitor` and `ctl` share; a bad value
// is a bad command line (exit 2) with the rule that it broke.

#include <CLI/CLI.hpp>
#include <string>

#include "ddmr/scenario/discovery_server.hpp"
#include "ddmr/scenario/robot_id.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::app {

/// `--discovery-server IPV4:PORT` (docs/telemetry.md, "Discovery").
inline CLI::Validator discovery_server_address() {
  return CLI::Validator(
      [](std::string& value) {
        std::string why;
        return scenario::parse_discovery_server(value, why) ? std::string() : why;
      },
      "IPV4:PORT");
}

/// `--robot-id ID`: the rule of telemetry.robot_id.
inline CLI::Validator robot_id() {
  return CLI::Validator(
      [](std::string& value) {
        const std::string why = scenario::robot_id_problem(value);
        return why.empty() ? why : "'" + text::escaped(value, 64) + "': " + why;
      },
      "ID");
}

}  // namespace ddmr::app
