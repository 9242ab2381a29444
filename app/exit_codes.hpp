#pragma once

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string_view>

#include "ddmr/config/config_error.hpp"

namespace ddmr::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;         ///< the run failed (fault, I/O error)
inline constexpr int kExitConfig = 2;          ///< bad command line, config or trajectory
inline constexpr int kExitRecoveredFault = 3;  ///< completed, but the link was lost and recovered
inline constexpr int kExitOperatorStop = 4;    ///< stopped safely by an operator (`ddmr ctl stop`)

/// Runs `body`, turning every exception into one line on stderr and an exit code.
template <typename F>
int guarded(std::string_view who, F&& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return kExitConfig;
  } catch (const std::invalid_argument& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return kExitConfig;
  } catch (const std::exception& e) {
    std::cerr << who << ": " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace ddmr::app
