#pragma once

// One number a controller reads from the scenario, described as data: where it is in the
// YAML, its default, the values it may take and whether `ddmr tune` searches it. The
// config loader and the tuner iterate over these (lib/control has no YAML of its own).

#include <limits>
#include <string>
#include <vector>

namespace ddmr::control {

/// The values a parameter may take: min <= v (min < v when min_exclusive) and v <= max.
struct ParameterRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool operator==(const ParameterRange&) const = default;
};

inline constexpr ParameterRange kPositive{0.0, std::numeric_limits<double>::infinity(), true};
inline constexpr ParameterRange kNonNegative{0.0, std::numeric_limits<double>::infinity(), false};

/// The bounds `ddmr tune` searches a parameter within, on its logarithm (so both are > 0).
/// The default, {0, 0}, means not tuned.
struct TuneRange {
  double lower = 0.0;
  double upper = 0.0;
  [[nodiscard]] bool tunable() const noexcept { return lower > 0.0 && upper > lower; }
  bool operator==(const TuneRange&) const = default;
};

struct ControllerParameter {
  /// The path below the YAML section `controller`, dot-separated: "variable_pid.x.a1",
  /// "sign". A tunable parameter is below its controller's own section, controller.<name>.
  std::string key;
  double default_value = 0.0;  ///< for a choice: the index of the default in `choices`
  ParameterRange range;        ///< numbers only
  TuneRange tune;
  /// Non-empty: a named choice (a YAML string); its value is the index of the name.
  std::vector<std::string> choices;
  bool operator==(const ControllerParameter&) const = default;
};

}  // namespace ddmr::control
