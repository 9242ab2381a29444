#include "ddmr/rt/periodic_loop.hpp"

#include <stdexcept>

namespace ddmr::rt {

PeriodicLoop::PeriodicLoop(const PeriodicLoopConfig& config)
    : config_(config),
      wake_latency_(config.histogram_buckets_us),
      exec_time_(config.histogram_buckets_us) {
  if (config.period_ns <= 0) {
    throw std::invalid_argument("the loop period must be > 0");
  }
}

std::int64_t PeriodicLoop::next_release(std::int64_t released, std::int64_t done_ns) noexcept {
  const std::int64_t period = config_.period_ns;
  std::int64_t next = released + period;
  if (done_ns > next) {
    // Releases next, next + P, ... up to done_ns have passed without a cycle starting.
    const std::int64_t missed = (done_ns - next) / period + 1;
    overruns_.store(overruns_.load(std::memory_order_relaxed) + static_cast<std::uint64_t>(missed),
                    std::memory_order_relaxed);
    if (config_.overrun_policy == OverrunPolicy::kSkipKeepPhase) {
      next += missed * period;
    }
  }
  return next;
}

}  // namespace ddmr::rt
