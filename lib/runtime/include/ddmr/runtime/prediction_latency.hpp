#pragma once

// The predictor's latency in `ddmr run` against the measured command latency
// (command_latency.hpp): with `controller.prediction.latency_s: auto` the prediction starts at
// its guess (one control period) and takes the measured latency once the run has settled
// (kSettle_s of trajectory time and kMinSamples commands measured), and again whenever the
// measurement moves more than half a period from what it uses; with a fixed latency a
// measured one more than a period away is a warning, once. The main thread decides
// (update()); the control thread reads used() with one relaxed load a period (no lock).

#include <atomic>
#include <cstdint>
#include <string>

namespace ddmr::runtime {

struct PredictionLatencyConfig {
  bool automatic = false;     ///< latency_s: auto
  double configured_s = 0.0;  ///< the latency in the config (auto: the first guess)
  double period_s = 0.01;     ///< the control period
  /// The prediction is on (or auto): a mismatch is worth a warning. Else only measured.
  bool compared = true;
};

class PredictionLatency {
 public:
  /// Trajectory time before the measurement is taken: the link and the clock map settle.
  static constexpr double kSettle_s = 2.0;
  /// Commands measured before the measurement is taken.
  static constexpr std::uint64_t kMinSamples = 50;
  /// The predictor's bound (PredictionConfig::latency_s, 0..0.5 s).
  static constexpr double kMax_s = 0.5;

  explicit PredictionLatency(const PredictionLatencyConfig& config) noexcept
      : config_(config), used_s_(config.configured_s) {}

  /// The measurement so far (its median, of `samples` commands) at `trajectory_s`: returns a
  /// line to print (a mismatch's warning, auto's adoption), else empty. One thread (main).
  std::string update(double trajectory_s, double measured_s, std::uint64_t samples);
  /// The measurement at the run's end, for the summary: recorded, never taken (the
  /// prediction is over). One thread (main).
  void note(double measured_s, std::uint64_t samples) noexcept {
    measured_s_.store(measured_s, std::memory_order_relaxed);
    samples_.store(samples, std::memory_order_relaxed);
  }

  /// What the prediction uses now. Any thread; real-time safe.
  [[nodiscard]] double used_s() const noexcept { return used_s_.load(std::memory_order_relaxed); }
  [[nodiscard]] const std::atomic<double>& used() const noexcept { return used_s_; }
  /// The last measurement given to update() (0 before any), and its count.
  [[nodiscard]] double measured_s() const noexcept {
    return measured_s_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t samples() const noexcept {
    return samples_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] bool automatic() const noexcept { return config_.automatic; }
  [[nodiscard]] bool compared() const noexcept { return config_.compared; }
  /// A fixed latency was warned about (more than a period off the measured one).
  [[nodiscard]] bool mismatch_warned() const noexcept { return warned_; }

 private:
  PredictionLatencyConfig config_;
  std::atomic<double> used_s_;
  std::atomic<double> measured_s_{0.0};
  std::atomic<std::uint64_t> samples_{0};
  bool adopted_ = false;
  bool warned_ = false;
};

}  // namespace ddmr::runtime
