#pragma once

// Which controller a scenario runs and the values of every registered controller's
// parameters (controller_parameter.hpp), held generically so that a scenario, the loader and
// the tuner need not know any controller's own config struct. Each controller turns these
// into its typed config once, when it is built (start-up only: this allocates).

#include <map>
#include <string>
#include <string_view>

namespace ddmr::control {

class ControllerConfig {
 public:
  std::string kind = "variable_pid";  ///< one of controller_kinds()

  /// The value set for `key` (a ControllerParameter::key), else the registered default.
  /// Throws std::invalid_argument when no registered controller declares `key`.
  [[nodiscard]] double value(std::string_view key) const;
  /// Throws std::invalid_argument when no registered controller declares `key`.
  void set(std::string_view key, double value);

  /// A choice parameter by name: choice("sign") is "stable" or "paper_literal". Both throw
  /// std::invalid_argument for an unknown key or name, or a key that is not a choice.
  [[nodiscard]] const std::string& choice(std::string_view key) const;
  void choose(std::string_view key, std::string_view name);

 private:
  /// Only the values set; the rest are the defaults, so a config made before a controller
  /// was registered still reads that controller's defaults.
  std::map<std::string, double, std::less<>> values_;
};

}  // namespace ddmr::control
