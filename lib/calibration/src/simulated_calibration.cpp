#include "ddmr/calibration/simulated_calibration.hpp"

#include <cmath>
#include <stdexcept>

#include "ddmr/calibration/procedure_driver.hpp"
#include "ddmr/scenario/scenario_builder.hpp"

namespace ddmr::calibration {
namespace {

/// Another stream than the plant's for the same seed (the plant seeds its mt19937_64 with
/// the seed itself).
constexpr std::uint64_t kTapeSeedOffset = 0x7a9e5eedULL;

}  // namespace

SimulatedCalibration run_simulated_calibration(const scenario::Scenario& scenario,
                                               const ProcedureConfig& procedure,
                                               const TapeMeasureConfig& tape) {
  if (!(scenario.control_rate_hz > 0.0) || !std::isfinite(scenario.control_rate_hz)) {
    throw std::invalid_argument("control_rate_hz must be > 0");
  }
  ProcedureDriver driver(procedure, scenario.robot);
  const auto robot = scenario::make_plant(scenario);
  robot->reset({});
  SimulatedCalibration out;
  out.true_stop_poses.resize(driver.record().rests.size());
  const double dt = 1.0 / scenario.control_rate_hz;
  // A bound on the loop, should the plan's clock never reach its end.
  const auto max_steps = static_cast<long>(std::ceil(driver.duration_s() / dt)) + 10;
  bool finished = false;
  for (long k = 0; k <= max_steps && !finished; ++k) {
    const plant::SensorReading r = robot->read_sensors();
    const ProcedureDriver::Output o =
        driver.step({r.t_s, r.left_counts, r.right_counts, r.imu_yaw_rad, true});
    if (o.rest_closed >= 0) {
      out.true_stop_poses[static_cast<std::size_t>(o.rest_closed)] = robot->true_pose();
    }
    finished = o.finished;
    if (!finished) {
      robot->step(o.command, dt);
    }
  }
  if (!finished) {
    throw std::logic_error("calibration: the simulated run did not finish its plan");
  }
  out.record = driver.record();
  out.duration_s = robot->time_s();
  TapeMeasure person(tape, scenario.realistic.seed + kTapeSeedOffset);
  for (std::size_t i = 0; i < out.record.motions.size(); ++i) {
    if (out.record.motions[i] != Segment::Kind::kStraight) {
      continue;
    }
    const kinematics::Pose2& a = out.true_stop_poses[i];
    const kinematics::Pose2& b = out.true_stop_poses[i + 1];
    const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    out.true_leg_lengths_m.push_back(length);
    out.measured_leg_lengths_m.push_back(person.measure(length));
  }
  return out;
}

}  // namespace ddmr::calibration
