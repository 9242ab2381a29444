#pragma once

// A person with a tape measure, for the simulator: what `ddmr calibrate` takes from the
// simulated robot's ground truth must carry the error a hand measurement has, never the
// exact truth. The marks on the floor and the reading of the tape together are off by a
// normal error of sigma_m; the tape is read to the nearest resolution_m. Seeded: runs repeat.

#include <cmath>
#include <cstdint>
#include <random>

namespace ddmr::calibration {

struct TapeMeasureConfig {
  double sigma_m = 0.002;       ///< marking the floor at the robot and reading the tape
  double resolution_m = 0.001;  ///< the tape's scale: millimetres

  /// The standard deviation of one reading: the person's error and the rounding to the
  /// scale (uniform over one division: resolution / sqrt 12).
  [[nodiscard]] double reading_sigma_m() const noexcept {
    return std::hypot(sigma_m, resolution_m / std::sqrt(12.0));
  }
};

class TapeMeasure {
 public:
  TapeMeasure(const TapeMeasureConfig& config, std::uint64_t seed);
  /// The length a person would read for a true distance of `true_m`.
  [[nodiscard]] double measure(double true_m);

 private:
  TapeMeasureConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace ddmr::calibration
