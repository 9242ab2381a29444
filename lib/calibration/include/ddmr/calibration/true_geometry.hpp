#pragma once

// The simulated robot's true geometry, what `ddmr calibrate` is judged against in the
// simulator: the robot as built (robot.wheel_radius_m, robot.wheel_separation_m, never the
// calibrated values) times the realistic plant's scales; the ideal plant has none.

#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::calibration {

/// Both radii set.
[[nodiscard]] kinematics::DiffDriveGeometry true_geometry(const scenario::Scenario& scenario);

}  // namespace ddmr::calibration
