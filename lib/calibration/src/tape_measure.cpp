#include "ddmr/calibration/tape_measure.hpp"

#include <cmath>
#include <stdexcept>

namespace ddmr::calibration {

TapeMeasure::TapeMeasure(const TapeMeasureConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  if (!(config.sigma_m >= 0.0) || !(config.resolution_m >= 0.0)) {
    throw std::invalid_argument("tape measure: sigma and resolution must be >= 0");
  }
}

double TapeMeasure::measure(double true_m) {
  const double marked = true_m + config_.sigma_m * normal_(rng_);
  if (config_.resolution_m > 0.0) {
    return std::round(marked / config_.resolution_m) * config_.resolution_m;
  }
  return marked;
}

}  // namespace ddmr::calibration
