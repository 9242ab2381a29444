#pragma once

// `ddmr run`'s backend registry: every HAL backend it can drive, by its hal.backend name, and
// how a run's configuration becomes that backend's own config. The runtime is the layer that
// sees every backend library (lib/hal, lib/hal_sim) and the scenario, so the table lives
// here, one line per backend; the config loader accepts exactly its names (a static_assert
// holds them equal to scenario::HalConfig::kBackends). docs/architecture.md, "Where to add:
// a HAL backend".

#include <memory>

#include "ddmr/hal/backend_registry.hpp"
#include "ddmr/hal/robot_link.hpp"
#include "ddmr/kinematics/pose.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::runtime {

/// What a backend is built from in `ddmr run`: the whole run's configuration (each factory
/// takes the fields its backend needs) and the pose the robot starts at (the reference's
/// first pose, where a simulated board puts its plant).
struct LinkSettings {
  const scenario::Scenario& scenario;
  kinematics::Pose2 start_pose;
};

using HalBackend = hal::Backend<LinkSettings>;

/// The registered backends. Real-time safe (a constant table).
[[nodiscard]] const hal::BackendRegistry<LinkSettings>& hal_backends() noexcept;

/// Builds, unopened, the backend settings.scenario.hal.backend names. Not real-time safe
/// (start-up). Throws std::invalid_argument when no backend has that name (the config loader
/// rejects one first; this is for hand-built scenarios) or the backend refuses its settings.
[[nodiscard]] std::unique_ptr<hal::RobotLink> make_link(const LinkSettings& settings);

}  // namespace ddmr::runtime
