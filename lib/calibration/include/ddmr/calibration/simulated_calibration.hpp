#pragma once

// `ddmr calibrate` on a simulated robot: the procedure driven on the scenario's plant (the
// one `ddmr sim` builds, at the control rate, with its command latency, motor lag, slip and
// IMU noise and drift), and the person with the tape measuring each straight leg on the
// simulated floor (the ground truth plus a hand measurement's error). Deterministic for the
// plant's seed. Offline: allocates.

#include <cstdint>
#include <vector>

#include "ddmr/calibration/calibration_record.hpp"
#include "ddmr/calibration/procedure.hpp"
#include "ddmr/calibration/tape_measure.hpp"
#include "ddmr/kinematics/pose.hpp"
#include "ddmr/scenario/scenario.hpp"

namespace ddmr::calibration {

struct SimulatedCalibration {
  CalibrationRecord record;
  std::vector<kinematics::Pose2> true_stop_poses;  ///< the ground truth at each stop's end
  std::vector<double> true_leg_lengths_m;          ///< each straight leg, start to end
  std::vector<double> measured_leg_lengths_m;      ///< the same as the tape read them
  double duration_s = 0.0;                         ///< the run, simulated time
};

/// The tape's seed is derived from the plant's (scenario.realistic.seed), so that one seed
/// gives one run. Throws std::invalid_argument for a bad plan or scenario.
[[nodiscard]] SimulatedCalibration run_simulated_calibration(const scenario::Scenario& scenario,
                                                             const ProcedureConfig& procedure,
                                                             const TapeMeasureConfig& tape);

}  // namespace ddmr::calibration
