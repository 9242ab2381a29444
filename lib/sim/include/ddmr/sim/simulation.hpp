#pragma once

// `ddmr sim`: a deterministic, single-threaded, faster-than-real-time run of one
// scenario. The control code is the same TrackingStep that `ddmr run` uses.

#include <functional>
#include <string>
#include <vector>

#include "ddmr/runlog/run_metrics.hpp"
#include "ddmr/runlog/step_record.hpp"
#include "ddmr/scenario/scenario.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::sim {

struct SimulationResult {
  runlog::RunSummary summary;
  std::vector<std::string> warnings;  ///< from building the curve
};

/// Builds the curve, reference, controller and plant from the scenario and runs it at
/// scenario.control_rate_hz until the reference ends (plus settle_s). `on_step`, when set,
/// sees every record (for the CSV). Throws on bad scenario input (see scenario_builder).
[[nodiscard]] SimulationResult run_simulation(
    const scenario::Scenario& scenario,
    const std::function<void(const runlog::StepRecord&)>& on_step = {});

/// The same with the curve and reference already built (the tuner runs one scenario many
/// times). They must come from the scenario's trajectory and profile.
[[nodiscard]] runlog::RunSummary run_simulation(
    const scenario::Scenario& scenario, const trajectory::NurbsCurve& curve,
    const trajectory::ReferenceTable& reference,
    const std::function<void(const runlog::StepRecord&)>& on_step = {});

}  // namespace ddmr::sim
