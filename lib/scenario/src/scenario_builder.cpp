#include "ddmr/scenario/scenario_builder.hpp"

#include <algorithm>
#include <cmath>

#include "ddmr/plant/ideal_plant.hpp"
#include "ddmr/plant/realistic_plant.hpp"
#include "ddmr/trajectory/curve_builder.hpp"
#include "ddmr/trajectory/limited_profile.hpp"
#include "ddmr/trajectory/paper_profile.hpp"
#include "ddmr/trajectory/tangent_break.hpp"

namespace ddmr::scenario {

trajectory::NurbsCurve build_curve(const TrajectoryConfig& config,
                                   std::vector<std::string>& warnings) {
  // A NURBS curve is affine invariant: translating its points translates it exactly, in
  // either mode, so the offset moves the path without changing its shape or its timing.
  std::vector<Eigen::Vector2d> points = config.points;
  for (Eigen::Vector2d& p : points) {
    p += config.offset_m;
  }
  trajectory::NurbsCurve curve =
      config.mode == TrajectoryConfig::Mode::kInterpolate
          ? trajectory::interpolate_points(points, config.degree, config.parametrization, warnings)
          : trajectory::curve_from_control_points(points, config.degree, config.weights);
  for (const trajectory::TangentBreak& b : trajectory::find_tangent_breaks(curve)) {
    if (std::abs(b.turn_rad) > trajectory::kTangentBreakMinTurnRad) {
      warnings.push_back("tangent break at " + trajectory::describe(b) +
                         ": the limited profile stops and turns in place there, the paper "
                         "profile refuses the curve");
    } else {
      warnings.push_back("C' vanishes at " + trajectory::describe(b) +
                         ": the limited profile stops there");
    }
  }
  return curve;
}

trajectory::ReferenceTable build_reference(const trajectory::NurbsCurve& curve,
                                           const ProfileConfig& profile,
                                           const kinematics::RobotDescription& robot) {
  if (profile.kind == ProfileConfig::Kind::kPaper) {
    return trajectory::make_paper_profile(curve, profile.limits.v_max_m_s, profile.table_period_s);
  }
  trajectory::SpeedLimits limits = profile.limits;
  limits.wheel_speed_max_rad_s = robot.wheel_speed_max_rad_s * profile.wheel_speed_fraction;
  // The wheel that turns fastest for a ground speed is the smaller one (calibrated radii).
  const kinematics::DiffDriveGeometry& g = robot.control_geometry();
  limits.wheel_radius_m = std::min(g.left_radius_m(), g.right_radius_m());
  limits.half_track_m = g.half_track_m();
  return trajectory::make_limited_profile(curve, limits, profile.table_period_s);
}

std::unique_ptr<plant::Plant> make_plant(const Scenario& scenario) {
  if (scenario.plant == PlantKind::kIdeal) {
    return std::make_unique<plant::IdealPlant>(scenario.robot);
  }
  return std::make_unique<plant::RealisticPlant>(scenario.robot, scenario.realistic);
}

bool uses_ground_truth(const Scenario& scenario) noexcept {
  switch (scenario.sim.state_source) {
    case StateSource::kGroundTruth:
      return true;
    case StateSource::kOdometry:
      return false;
    case StateSource::kAuto:
      break;
  }
  return scenario.plant == PlantKind::kIdeal;
}

}  // namespace ddmr::scenario
