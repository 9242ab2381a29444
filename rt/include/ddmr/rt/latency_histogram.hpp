#pragma once

// A fixed histogram of durations, as cyclictest keeps: 1 us buckets from 0 up to the
// bucket count, plus one overflow bucket. One thread records (real-time safe, no RMW
// atomics: single-writer loads and stores); any thread may read concurrently.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace ddmr::rt {

class LatencyHistogram {
 public:
  /// Allocates `buckets_us` + 1 counters (not real-time safe).
  explicit LatencyHistogram(std::size_t buckets_us = 10000);

  /// Writer only. Negative durations count as 0. Real-time safe.
  void record_ns(std::int64_t duration_ns) noexcept;

  /// Writer only, while no one records. Not for the control loop (O(buckets)).
  void reset() noexcept;

  [[nodiscard]] std::uint64_t count() const noexcept {
    return count_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t overflow() const noexcept;
  [[nodiscard]] std::int64_t max_ns() const noexcept {
    return max_ns_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::int64_t min_ns() const noexcept;
  [[nodiscard]] double mean_ns() const noexcept;
  /// The upper edge (in us) of the bucket holding quantile q in [0, 1]; overflow reports
  /// the maximum. 0 when empty. O(buckets): call it from a non-real-time thread.
  [[nodiscard]] double percentile_us(double q) const noexcept;
  [[nodiscard]] std::size_t bucket_count() const noexcept { return buckets_; }
  /// Count of bucket i (i == bucket_count() is the overflow bucket).
  [[nodiscard]] std::uint64_t bucket(std::size_t i) const noexcept;

 private:
  std::size_t buckets_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> counts_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> sum_ns_{0};
  std::atomic<std::int64_t> max_ns_{0};
  std::atomic<std::int64_t> min_ns_{INT64_MAX};
};

}  // namespace ddmr::rt
