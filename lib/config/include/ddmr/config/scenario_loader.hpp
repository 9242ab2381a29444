#pragma once

// Reads the YAML schema of docs/config.md into a scenario::Scenario. Strict: unknown keys,
// missing required keys, duplicate keys (which yaml-cpp accepts silently), wrong types
// and out-of-range values are ConfigErrors naming file:line:col and the dotted key.

#include <string>

#include "ddmr/config/config_error.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::config {

/// Throws ConfigError (also for a missing or unreadable file and YAML syntax errors).
[[nodiscard]] scenario::Scenario load_scenario(const std::string& path);

/// The same from text; `source_name` stands in for the file name in messages.
[[nodiscard]] scenario::Scenario parse_scenario(const std::string& yaml_text,
                                                const std::string& source_name);

}  // namespace ddmr::config
