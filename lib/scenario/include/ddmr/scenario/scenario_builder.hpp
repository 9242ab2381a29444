#pragma once

// Turns a Scenario into the objects a run needs. Start-up only: allocates, and throws
// trajectory::CurveError or std::invalid_argument with a one-line message on bad input.

#include <memory>
#include <string>
#include <vector>

#include "ddmr/plant/plant.hpp"
#include "ddmr/scenario/scenario.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::scenario {

/// The curve; `warnings` receives a line for each dropped duplicate point (interpolate mode)
/// and each tangent break (position, parameter, turn angle).
[[nodiscard]] trajectory::NurbsCurve build_curve(const TrajectoryConfig& config,
                                                 std::vector<std::string>& warnings);

[[nodiscard]] trajectory::ReferenceTable build_reference(const trajectory::NurbsCurve& curve,
                                                         const ProfileConfig& profile,
                                                         const kinematics::RobotDescription& robot);

/// The plant the scenario names; the realistic plant takes the robot's wheel limits.
[[nodiscard]] std::unique_ptr<plant::Plant> make_plant(const Scenario& scenario);

[[nodiscard]] bool uses_ground_truth(const Scenario& scenario) noexcept;

}  // namespace ddmr::scenario
