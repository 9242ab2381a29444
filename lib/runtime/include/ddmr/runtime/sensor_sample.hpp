#pragma once

// What the I/O thread hands the control thread for each sensor report: the frame, and beside
// it the ground truth when the backend has one (a simulated board). The control cycle steers
// from `frame` only and copies `truth` into the log record only. Trivially copyable (the
// element of the sensor SPSC queue), so the hand-over allocates nothing.

#include "ddmr/hal/ground_truth.hpp"
#include "ddmr/hal/sensor_frame.hpp"

namespace ddmr::runtime {

struct SensorSample {
  hal::SensorFrame frame;
  hal::GroundTruth truth;  ///< truth.valid only on a simulated backend
};

}  // namespace ddmr::runtime
