#pragma once

#include <string>
#include <vector>

#include "ddmr/telemetry/dds_config.hpp"

namespace ddmr::app {

struct WebMonitorOptions {
  telemetry::DdsConfig dds;  ///< domain, profile, and the monitor's identity when secured
  std::string robot;         ///< empty: every robot on the domain
  std::string listen;        ///< --web [ADDR:]PORT; empty: no web view
  std::string foxglove;      ///< --foxglove [ADDR:]PORT; empty: no Foxglove server
  std::vector<std::string> foxglove_origins;  ///< --foxglove-origin: web apps allowed
};

/// `ddmr monitor --web` and/or `--foxglove` (docs/foxglove.md): serves the web view, the
/// Foxglove WebSocket server or both, from one DDS reader, until SIGINT or SIGTERM. Prints
/// the URLs on stdout once listening, the ws:// one first. Returns an exit code
/// (app/exit_codes.hpp); throws what `guarded` turns into one (a bad --web or --foxglove is
/// std::invalid_argument: exit 2).
int run_web_monitor(const WebMonitorOptions& options);

}  // namespace ddmr::app
