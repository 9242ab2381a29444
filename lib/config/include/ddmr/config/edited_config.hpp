#pragma once

// A copy of a scenario file with some keys set: what `ddmr tune --out` and
// `ddmr calibrate --out` write. The rest of the file is kept as yaml-cpp re-emits it (its
// comments are not), and the header says which command wrote it and what it found.

#include <string>
#include <variant>
#include <vector>

namespace ddmr::config {

/// One key to set: a dotted path below the root ("controller.kind", "robot.calibrated.
/// wheel_radius_left_m"), created when absent, and its value.
struct ConfigSetting {
  std::string path;
  std::variant<double, std::string> value;
};

/// The YAML of `source_path` with each setting applied in order, preceded by `header` as
/// comment lines. Throws ConfigError when the file cannot be read or parsed.
[[nodiscard]] std::string edited_config_yaml(const std::string& source_path,
                                             const std::vector<ConfigSetting>& settings,
                                             const std::string& header);

}  // namespace ddmr::config
