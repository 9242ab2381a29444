#pragma once

// The robot, once: its geometry, its wheels' limits and its encoders. Built once from the
// configuration (robot.*) and passed by const reference to everything that needs a
// physical fact of the robot (the plants, the estimator, the tracking step, the profile, the
// simulated board, the serial link's HELLO check), so that each fact has one default, here.
// The firmware states its own counts per revolution in its HELLO, which the host checks
// against this (docs/protocol.md).
//
// Two geometries: `geometry` is the robot as built (robot.wheel_radius_m,
// robot.wheel_separation_m), which the simulated plants take as their basis (their true
// wheels are it times their own scales); `calibrated` is what `ddmr calibrate` measured
// (robot.calibrated.*). The estimator, the controller's inverse kinematics and the profile
// use control_geometry(): the calibrated one when there is one. A calibrated config is thus
// the same physical robot, only better known (docs/calibration.md).

#include <optional>

#include "ddmr/kinematics/diff_drive.hpp"

namespace ddmr::kinematics {

/// Encoder counts per wheel revolution of the paper's robot: 500 CPR x 4 edges x 14:1
/// gearbox. The one default of robot.encoder_counts_per_rev; everything else that needs a
/// default takes this one (tests/one_default_test.cmake checks that the number is written
/// nowhere else in lib/, app/ and rt/).
inline constexpr double kDefaultEncoderCountsPerRev = 28000.0;

struct RobotDescription {
  DiffDriveGeometry geometry;  ///< as built: r = 0.0475 m, 2l = 0.3 m (the paper's robot)
  double wheel_speed_max_rad_s = 10.0;
  double wheel_accel_max_rad_s2 = 40.0;
  /// Encoder counts per wheel revolution.
  double encoder_counts_per_rev = kDefaultEncoderCountsPerRev;
  /// Measured by `ddmr calibrate` (per-wheel radii, effective separation); none: as built.
  std::optional<DiffDriveGeometry> calibrated{};

  /// The geometry the software believes: calibrated when measured, otherwise as built.
  [[nodiscard]] const DiffDriveGeometry& control_geometry() const noexcept {
    return calibrated ? *calibrated : geometry;
  }
};

}  // namespace ddmr::kinematics
