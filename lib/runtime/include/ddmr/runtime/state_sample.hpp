#pragma once

#include <cstdint>

#include "ddmr/hal/link_health.hpp"
#include "ddmr/sim/step_record.hpp"

namespace ddmr::runtime {

/// What the control thread tells the telemetry thread each period. Trivially copyable.
struct StateSample {
  std::uint64_t cycle = 0;
  sim::StepRecord record;  ///< the same row `ddmr sim` logs
  bool saturated = false;
  bool has_truth = false;  ///< record.truth is the simulator's ground truth
  hal::LinkHealth link = hal::LinkHealth::kOk;
  std::uint32_t sensor_sequence = 0;
};

}  // namespace ddmr::runtime
