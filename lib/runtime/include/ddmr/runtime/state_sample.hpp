#pragma once

#include <cstdint>

#include "ddmr/hal/link_health.hpp"
#include "ddmr/runlog/step_record.hpp"

namespace ddmr::runtime {

/// What the control thread tells the telemetry thread each period. Trivially copyable.
struct StateSample {
  std::uint64_t cycle = 0;  ///< the period it is of (the final sample's too)
  /// The same row `ddmr sim` logs. In a period that does not control (held: link lost,
  /// paused, e-stopped; or a stop or fault that ends the run) it is the robot as the newest
  /// frame measured it (wheels, pose, truth, the errors against the reference where it is
  /// held), with a zero command.
  runlog::StepRecord record;
  bool saturated = false;
  bool has_truth = false;  ///< record.truth is the simulator's ground truth
  hal::LinkHealth link = hal::LinkHealth::kOk;
  std::uint32_t sensor_sequence = 0;
  std::uint8_t run_state = 1;   ///< RunState: 1 tracking, 2 holding, 3 done, 4 fault
  std::uint8_t fault = 0;       ///< Fault
  bool stop_requested = false;  ///< the run ended on SIGINT/SIGTERM
  bool final = false;           ///< the last sample of the run
  /// The estimate's health (estimation::EstimateLevel, EstimateReason), beside the link's.
  std::uint8_t estimate_level = 0;
  std::uint8_t estimate_reason = 0;
};

}  // namespace ddmr::runtime
