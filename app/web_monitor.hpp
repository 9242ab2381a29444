#pragma once

#include <string>

#include "ddmr/telemetry/dds_config.hpp"

namespace ddmr::app {

struct WebMonitorOptions {
  telemetry::DdsConfig dds;  ///< domain, profile, and the monitor's identity when secured
  std::string robot;         ///< empty: every robot on the domain
  std::string listen;        ///< [ADDR:]PORT
};

/// `ddmr monitor --web`: serves the web view until SIGINT or SIGTERM. Prints the URL on
/// stdout once listening. Returns an exit code (app/exit_codes.hpp); throws what
/// `guarded` turns into one (a bad --web is std::invalid_argument: exit 2).
int run_web_monitor(const WebMonitorOptions& options);

}  // namespace ddmr::app
