#pragma once

#include <stdexcept>
#include <string>

namespace ddmr::config {

/// A configuration that cannot be used. what() is one line: "FILE:LINE:COL: KEY: reason"
/// (LINE and COL are 1-based; they are omitted where no position applies, e.g. a file
/// that cannot be opened).
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace ddmr::config
