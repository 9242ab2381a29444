#include "ddmr/rt/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace ddmr::rt {
namespace {

template <typename A, typename V>
void bump(A& atomic, V by) noexcept {
  atomic.store(atomic.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}

}  // namespace

LatencyHistogram::LatencyHistogram(std::size_t buckets_us)
    : buckets_(std::max<std::size_t>(buckets_us, 1)),
      counts_(std::make_unique<std::atomic<std::uint64_t>[]>(buckets_ + 1)) {
  reset();
}

void LatencyHistogram::record_ns(std::int64_t duration_ns) noexcept {
  duration_ns = std::max<std::int64_t>(duration_ns, 0);
  const auto us = static_cast<std::size_t>(duration_ns / 1000);
  bump(counts_[std::min(us, buckets_)], 1u);
  bump(count_, 1u);
  bump(sum_ns_, duration_ns);
  if (duration_ns > max_ns_.load(std::memory_order_relaxed)) {
    max_ns_.store(duration_ns, std::memory_order_relaxed);
  }
  if (duration_ns < min_ns_.load(std::memory_order_relaxed)) {
    min_ns_.store(duration_ns, std::memory_order_relaxed);
  }
}

void LatencyHistogram::reset() noexcept {
  for (std::size_t i = 0; i <= buckets_; ++i) {
    counts_[i].store(0, std::memory_order_relaxed);
  }
  count_.store(0, std::memory_order_relaxed);
  sum_ns_.store(0, std::memory_order_relaxed);
  max_ns_.store(0, std::memory_order_relaxed);
  min_ns_.store(INT64_MAX, std::memory_order_relaxed);
}

std::uint64_t LatencyHistogram::overflow() const noexcept {
  return counts_[buckets_].load(std::memory_order_relaxed);
}

std::uint64_t LatencyHistogram::bucket(std::size_t i) const noexcept {
  return i <= buckets_ ? counts_[i].load(std::memory_order_relaxed) : 0;
}

std::int64_t LatencyHistogram::min_ns() const noexcept {
  const std::int64_t m = min_ns_.load(std::memory_order_relaxed);
  return m == INT64_MAX ? 0 : m;
}

double LatencyHistogram::mean_ns() const noexcept {
  const std::uint64_t n = count();
  return n == 0 ? 0.0
                : static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) /
                      static_cast<double>(n);
}

double LatencyHistogram::percentile_us(double q) const noexcept {
  std::uint64_t total = 0;
  for (std::size_t i = 0; i <= buckets_; ++i) {
    total += counts_[i].load(std::memory_order_relaxed);
  }
  if (total == 0) {
    return 0.0;
  }
  q = std::clamp(q, 0.0, 1.0);
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < buckets_; ++i) {
    seen += counts_[i].load(std::memory_order_relaxed);
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      return static_cast<double>(i + 1);
    }
  }
  return static_cast<double>(max_ns()) / 1000.0;
}

}  // namespace ddmr::rt
