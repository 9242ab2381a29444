#include "ddmr/runtime/prediction_latency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ddmr::runtime {

std::string PredictionLatency::update(double trajectory_s, double measured_s,
                                      std::uint64_t samples) {
  measured_s_.store(measured_s, std::memory_order_relaxed);
  samples_.store(samples, std::memory_order_relaxed);
  if (!config_.compared || trajectory_s < kSettle_s || samples < kMinSamples) {
    return {};
  }
  const double period = config_.period_s;
  char line[400];
  if (config_.automatic) {
    const double used = used_s();
    if (adopted_ && std::abs(measured_s - used) <= period / 2) {
      return {};
    }
    const double take = std::clamp(measured_s, 0.0, kMax_s);
    used_s_.store(take, std::memory_order_relaxed);
    std::snprintf(line, sizeof line,
                  "controller.prediction.latency_s: auto: the prediction takes the measured "
                  "command latency, %.1f ms (median of %llu commands), in place of %.1f ms",
                  take * 1e3, static_cast<unsigned long long>(samples), used * 1e3);
    adopted_ = true;
    return line;
  }
  const double off_periods = (config_.configured_s - measured_s) / period;
  if (warned_ || std::abs(off_periods) <= 1.0) {
    return {};
  }
  warned_ = true;
  // latency_periods takes 0..8 (scenario_loader.cpp); beyond, auto is the one answer.
  const long periods = std::lround(std::min(measured_s, kMax_s) / period);
  char hint[64] = "";
  if (periods <= 8) {
    std::snprintf(hint, sizeof hint, "controller.prediction.latency_periods: %ld or ", periods);
  }
  std::snprintf(line, sizeof line,
                "warning: controller.prediction.latency_s (%.4g s) is not the measured command "
                "latency (%.1f ms, median of %llu commands, %.3g ms a period): the prediction is "
                "%.2g periods off; give %slatency_s: auto",
                config_.configured_s, measured_s * 1e3, static_cast<unsigned long long>(samples),
                period * 1e3, off_periods, hint);
  return line;
}

}  // namespace ddmr::runtime
