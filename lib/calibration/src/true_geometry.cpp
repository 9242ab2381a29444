#include "ddmr/calibration/true_geometry.hpp"

namespace ddmr::calibration {

kinematics::DiffDriveGeometry true_geometry(const scenario::Scenario& s) {
  kinematics::DiffDriveGeometry g = s.robot.geometry;
  g.wheel_radius_left_m = g.left_radius_m();
  g.wheel_radius_right_m = g.right_radius_m();
  if (s.plant == scenario::PlantKind::kRealistic) {
    *g.wheel_radius_left_m *= s.realistic.wheel_radius_scale_left;
    *g.wheel_radius_right_m *= s.realistic.wheel_radius_scale_right;
    g.wheel_separation_m *= s.realistic.wheel_separation_scale;
  }
  return g;
}

}  // namespace ddmr::calibration
