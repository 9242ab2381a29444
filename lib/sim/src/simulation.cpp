#include "ddmr/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ddmr/control/controller_factory.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/kinematics/angle.hpp"
#include "ddmr/loop/tracking_step.hpp"
#include "ddmr/scenario/control_stack.hpp"
#include "ddmr/scenario/scenario_builder.hpp"

namespace ddmr::sim {
namespace {

estimation::EstimatorInput to_input(const plant::SensorReading& r) noexcept {
  return {r.t_s, r.left_counts, r.right_counts, r.imu_yaw_rad, true, r.imu_yaw_rate_rad_s};
}

/// A prediction that looks across another latency than the simulated plant's: a warning
/// from half a period off (at 20 Hz, 10 ms predicted against one period of 50 ms took the
/// paper's path from 4.2 to 46.6 mm, issue 26).
void warn_on_prediction_mismatch(const scenario::Scenario& s, std::vector<std::string>& warnings) {
  if (s.plant != scenario::PlantKind::kRealistic || !s.tracking.prediction.enabled() ||
      s.prediction_latency_auto) {
    return;
  }
  const double period_s = 1.0 / s.control_rate_hz;
  const double plant_s = s.realistic.command_latency_steps * period_s;
  const double predicted_s = s.tracking.prediction.latency_s;
  if (std::abs(predicted_s - plant_s) >= 0.5 * period_s) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "controller.prediction.latency_s (%.4g s) is not the simulated plant's command "
                  "latency (plant.command_latency_steps %d = %.4g s at %.4g Hz): the prediction "
                  "looks %.3g periods off; give controller.prediction.latency_periods: %d",
                  predicted_s, s.realistic.command_latency_steps, plant_s, s.control_rate_hz,
                  (predicted_s - plant_s) / period_s, s.realistic.command_latency_steps);
    warnings.emplace_back(line);
  }
}

// latency_s: auto: what ddmr run measures, the simulator knows: the realistic plant's
// latency, within the predictor's 0.5 s as ddmr run clamps it; the ideal plant has none.
double known_latency_s(const scenario::Scenario& scenario) {
  constexpr double kMaxPredictionLatency_s = 0.5;
  return scenario.plant == scenario::PlantKind::kRealistic
             ? std::min(scenario.realistic.command_latency_steps / scenario.control_rate_hz,
                        kMaxPredictionLatency_s)
             : 0.0;
}

// Throws std::invalid_argument when `run_s` at `dt` needs more steps than the simulation (or
// the realistic plant's integration) is sized for.
void check_run_size(const scenario::Scenario& scenario, double run_s, double dt) {
  if (!(run_s / dt <= kMaxSimSteps)) {
    std::ostringstream why;
    why << "the simulation would take " << run_s / dt << " control steps (" << run_s << " s at "
        << scenario.control_rate_hz << " Hz), more than the " << kMaxSimSteps
        << " it is sized for: raise profile.v_max_m_s, or lower control_rate_hz or sim.settle_s";
    throw std::invalid_argument(why.str());
  }
  // The realistic plant integrates each period in sub-steps of plant.integration_step_s.
  if (const double substeps = run_s / std::min(dt, scenario.realistic.integration_step_s);
      scenario.plant == scenario::PlantKind::kRealistic && !(substeps <= kMaxPlantSubsteps)) {
    std::ostringstream why;
    why << "the realistic plant would take " << substeps << " integration steps (" << run_s
        << " s every " << scenario.realistic.integration_step_s << " s), more than the "
        << kMaxPlantSubsteps << " it is sized for: raise plant.integration_step_s";
    throw std::invalid_argument(why.str());
  }
}

}  // namespace

SimulationResult run_simulation(const scenario::Scenario& scenario,
                                const std::function<void(const runlog::StepRecord&)>& on_step) {
  SimulationResult result;
  const trajectory::NurbsCurve curve = scenario::build_curve(scenario.trajectory, result.warnings);
  warn_on_prediction_mismatch(scenario, result.warnings);
  const trajectory::ReferenceTable reference =
      scenario::build_reference(curve, scenario.profile, scenario.robot);
  result.summary = run_simulation(scenario, curve, reference, on_step);
  return result;
}

runlog::RunSummary run_simulation(const scenario::Scenario& scenario,
                                  const trajectory::NurbsCurve& curve,
                                  const trajectory::ReferenceTable& reference,
                                  const std::function<void(const runlog::StepRecord&)>& on_step) {
  if (!(scenario.control_rate_hz > 0.0) || !std::isfinite(scenario.control_rate_hz)) {
    throw std::invalid_argument("control_rate_hz must be > 0");
  }
  scenario::ControlStack stack(scenario, reference);
  loop::TrackingStep& tracking = stack.tracking();
  if (scenario.prediction_latency_auto) {
    tracking.set_prediction_latency_s(known_latency_s(scenario));
  }
  // The plant's clock runs through the rest before the motion: a push stays at its
  // trajectory time.
  const bool truth = scenario::uses_ground_truth(scenario);
  const double rest_s = truth ? 0.0 : std::max(0.0, scenario.estimator.rest_s);
  scenario::Scenario plant_scenario = scenario;
  if (plant_scenario.realistic.push_at_s >= 0.0) {
    plant_scenario.realistic.push_at_s += rest_s;
  }
  const auto robot = scenario::make_plant(plant_scenario);

  const trajectory::ReferenceSample first = reference.sample(0.0);
  const kinematics::Pose2 start{
      first.x_m + scenario.sim.initial_offset.x_m, first.y_m + scenario.sim.initial_offset.y_m,
      kinematics::wrap_angle(first.theta_rad + scenario.sim.initial_offset.theta_rad)};
  robot->reset(start);
  tracking.start(start, to_input(robot->read_sensors()));

  const double dt = 1.0 / scenario.control_rate_hz;
  // At rest: the filter learns the gyro's bias from what the IMU does while the wheels stand.
  for (long k = 0; k < static_cast<long>(std::ceil(rest_s / dt - 1e-9)); ++k) {
    robot->step({}, dt);
    (void)tracking.observe(to_input(robot->read_sensors()));
  }
  const double run_s = reference.duration_s() + std::max(0.0, scenario.sim.settle_s);
  check_run_size(scenario, run_s, dt);
  const auto steps = static_cast<long>(std::ceil(run_s / dt - 1e-9));
  runlog::RunMetrics metrics(curve, reference.duration_s(), reference.length_m(),
                             scenario.sim.contour_error);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const kinematics::Pose2 true_pose = robot->true_pose();
    const loop::TrackingResult r =
        tracking.step(t, dt, to_input(robot->read_sensors()), truth ? &true_pose : nullptr);
    const runlog::StepRecord record = runlog::make_record(t, r, true_pose, robot->wheel_speeds());
    metrics.add(record, r.saturated);
    if (on_step) {
      on_step(record);
    }
    if (r.estimate.health.level == estimation::EstimateLevel::kLost) {
      break;  // as `ddmr run` stops (Fault::kEstimateLost): no steering from a lost pose
    }
    robot->step(r.wheel_command, dt);
  }
  runlog::RunSummary summary = metrics.summary();
  summary.controller = std::string(stack.controller().name());
  summary.plant = std::string(robot->name());
  summary.rate_hz = scenario.control_rate_hz;
  return summary;
}

}  // namespace ddmr::sim
