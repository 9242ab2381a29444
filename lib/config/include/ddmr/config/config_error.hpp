#pragma once

#include <stdexcept>
#include <string>

namespace ddmr::config {

/// A configuration that cannot be used. what() is one line: "FILE:LINE:COL: KEY: reason"
/// (LINE and COL are 1-based; they are omitted where no position applies, e.g. a file
/// that cannot be opened). It carries bytes of the file (the values and keys it echoes, cut
/// to a few dozen bytes so that the reason stays on the line) and the file's path, as they
/// are: print it through ddmr/text/untrusted_text.hpp's rule, as `ddmr`'s commands do.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace ddmr::config
