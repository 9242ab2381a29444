#pragma once

// Writes a copy of a scenario file with tuned controller coefficients (`ddmr tune --out`).

#include <string>
#include <utility>
#include <vector>

namespace ddmr::config {

/// The YAML of `source_path` with controller.kind = `kind`, each (key, value) set under
/// controller.<kind> (dotted paths like "x.a1" or "kx_1_s", any depth), plant.kind = `plant_kind`
/// and control_rate_hz = `rate_hz`, preceded by `header` as comment lines. Throws ConfigError.
[[nodiscard]] std::string tuned_config_yaml(
    const std::string& source_path, const std::string& kind,
    const std::vector<std::pair<std::string, double>>& values, const std::string& plant_kind,
    double rate_hz, const std::string& header);

}  // namespace ddmr::config
