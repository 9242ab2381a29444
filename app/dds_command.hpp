#pragma once

// How a command that joins DDS as a client (`ddmr monitor`, `ddmr ctl`) starts and fails:
// --keystore and --enclave go together; a DDS Security refusal is a configuration error
// (exit 2, the reason on one line, never plain DDS instead); any other DDS failure exit 1.

#include <iostream>
#include <string>
#include <utility>

#include "ddmr/telemetry/dds_participant.hpp"
#include "exit_codes.hpp"

namespace ddmr::app {

/// Runs `body() -> int` for the command `who` ("ddmr ctl") and maps DDS errors to exit codes.
template <typename Body>
int run_dds_command(const char* who, const std::string& keystore, const std::string& enclave,
                    Body&& body) {
  if (keystore.empty() != enclave.empty()) {
    std::cerr << who << ": --keystore and --enclave go together\n";
    return kExitConfig;
  }
  try {
    return std::forward<Body>(body)();
  } catch (const telemetry::DdsSecurityError& e) {
    std::cerr << who << ": DDS Security: " << escaped_text(e.what()) << "\n";
    return kExitConfig;
  } catch (const telemetry::DdsError& e) {
    std::cerr << who << ": " << escaped_text(e.what()) << "\n";
    return kExitRuntime;
  }
}

}  // namespace ddmr::app
