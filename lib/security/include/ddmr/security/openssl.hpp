#pragma once

// Runs Debian's openssl command-line tool (the one ddmr drives for its keystore, so that
// nothing is hand-rolled cryptography). Not real-time safe: start-up and `ddmr keys` only.

#include <string>
#include <vector>

namespace ddmr::security {

struct OpensslResult {
  int exit_code = -1;  ///< -1: it could not be started
  std::string output;  ///< stdout and stderr together
};

/// `openssl ARGS...`, found on PATH, with stdin from /dev/null.
[[nodiscard]] OpensslResult run_openssl(const std::vector<std::string>& args);

}  // namespace ddmr::security
