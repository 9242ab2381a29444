#pragma once

// How a backend is chosen: one table of {name, factory}, one line per backend, looked up by
// the name a run's configuration gives (hal.backend). The HAL defines the table's shape; the
// table itself is written where every backend and the run's settings are visible (for
// `ddmr run`, lib/runtime/src/hal_backends.cpp), because the HAL may not depend on its sibling
// backends (lib/hal_sim), as ArduPilot's AP_HAL does not depend on its boards. `Settings` is
// what the wiring layer builds a link from; each backend library itself takes only its own
// config struct (SerialLinkConfig, hal_sim::SimulatedLinkConfig). docs/architecture.md,
// "Where to add: a HAL backend".

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "ddmr/hal/robot_link.hpp"

namespace ddmr::hal {

template <typename Settings>
struct Backend {
  std::string_view name;  ///< as hal.backend spells it; also RobotLink::name()
  /// Builds the link, not yet opened. Not real-time safe (allocates); throws
  /// std::invalid_argument on settings the backend cannot run with.
  std::unique_ptr<RobotLink> (*make)(const Settings& settings) = nullptr;
};

template <typename Settings>
class BackendRegistry {
 public:
  constexpr explicit BackendRegistry(std::span<const Backend<Settings>> backends) noexcept
      : backends_(backends) {}

  /// The backend of that name, or null. Real-time safe (no allocation), but used at start-up.
  [[nodiscard]] constexpr const Backend<Settings>* find(std::string_view name) const noexcept {
    for (const Backend<Settings>& b : backends_) {
      if (b.name == name) {
        return &b;
      }
    }
    return nullptr;
  }

  [[nodiscard]] constexpr std::span<const Backend<Settings>> backends() const noexcept {
    return backends_;
  }

  /// "simulated, serial": the names, for an error message. Not real-time safe (allocates).
  [[nodiscard]] std::string names() const {
    std::string out;
    for (const Backend<Settings>& b : backends_) {
      out += (out.empty() ? "" : ", ") + std::string(b.name);
    }
    return out;
  }

 private:
  std::span<const Backend<Settings>> backends_;
};

}  // namespace ddmr::hal
