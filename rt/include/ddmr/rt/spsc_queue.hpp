#pragma once

// A bounded single-producer single-consumer queue, after rigtorp/SPSCQueue.
// - One allocation, in the constructor; try_push and try_pop are wait-free and never
//   allocate, lock or block, so both ends may run on a SCHED_FIFO thread.
// - The write and read indices live on their own cache lines so that the producer and the
//   consumer do not invalidate each other's line on every operation (false sharing); each
//   side also keeps a cached copy of the other's index and reloads it only when the queue
//   looks full (producer) or empty (consumer), which saves a cache miss per call.
// - The slot array starts on a cache line and is padded by a line on both sides, so that a
//   64-byte item occupies exactly one line (an unaligned one would straddle two, and cost two
//   misses per hand-over) and the end slots share no line with neighbouring heap objects.
// - T must be trivially copyable: slots are plain storage, copied with operator=.
// - Counters: drops (try_push on a full queue) and the high-water mark of the backlog. The
//   consumer measures the backlog when it reloads the write index (whenever its cached view
//   runs empty), which costs it nothing extra; measuring on the producer's side would put a
//   read of the consumer's line on every push.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace ddmr::rt {

/// The distance that keeps two hot variables from interfering: 128 bytes, two 64-byte lines,
/// because x86 cores prefetch the adjacent line of a pair and so share 128-byte blocks
/// between cores (the Raspberry Pi 4's Cortex-A72 has 64-byte lines; 128 costs it only
/// memory). GCC's std::hardware_destructive_interference_size warns that it may change
/// between builds, so it is not used.
inline constexpr std::size_t kCacheLineBytes = 128;

template <typename T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "SpscQueue slots are copied as plain data");

 public:
  /// Holds up to `capacity` items. Not real-time safe (allocates). Throws
  /// std::invalid_argument for capacity 0.
  explicit SpscQueue(std::size_t capacity)
      : capacity_(capacity), slots_(capacity + 1 + 2 * kPadding) {
    if (capacity == 0) {
      throw std::invalid_argument("SpscQueue capacity must be > 0");
    }
    storage_.reset(
        static_cast<T*>(::operator new (sizeof(T) * slots_, std::align_val_t{kCacheLineBytes})));
    std::uninitialized_value_construct_n(storage_.get(), slots_);  // touches every page now
  }

  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  /// Producer only. False (and the drop counter incremented) when full. Real-time safe.
  [[nodiscard]] bool try_push(const T& item) noexcept {
    const std::size_t write = write_index_.load(std::memory_order_relaxed);
    const std::size_t next = write + 1 == ring_size() ? 0 : write + 1;
    if (next == read_index_cache_) {
      read_index_cache_ = read_index_.load(std::memory_order_acquire);
      if (next == read_index_cache_) {
        drops_.store(drops_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    storage_.get()[write + kPadding] = item;
    write_index_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer only. False when empty. Real-time safe.
  [[nodiscard]] bool try_pop(T& out) noexcept {
    const std::size_t read = read_index_.load(std::memory_order_relaxed);
    if (read == write_index_cache_) {
      write_index_cache_ = write_index_.load(std::memory_order_acquire);
      if (read == write_index_cache_) {
        return false;
      }
      // A fresh view of the producer: the backlog now is exact.
      const std::size_t backlog = occupancy(write_index_cache_, read);
      if (backlog > high_water_.load(std::memory_order_relaxed)) {
        high_water_.store(backlog, std::memory_order_relaxed);
      }
    }
    out = storage_.get()[read + kPadding];
    read_index_.store(read + 1 == ring_size() ? 0 : read + 1, std::memory_order_release);
    return true;
  }

  /// Consumer only: pops everything and keeps the newest in `out`. Returns how many were
  /// popped (0 leaves `out` untouched). Real-time safe.
  std::size_t pop_latest(T& out) noexcept {
    std::size_t n = 0;
    while (try_pop(out)) {
      ++n;
    }
    return n;
  }

  /// Either side; exact only when the other side is idle.
  [[nodiscard]] std::size_t size_approx() const noexcept {
    return occupancy(write_index_.load(std::memory_order_acquire),
                     read_index_.load(std::memory_order_acquire));
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::uint64_t drops() const noexcept {
    return drops_.load(std::memory_order_relaxed);
  }
  /// The largest backlog the consumer found (exact at the moments it looked).
  [[nodiscard]] std::size_t high_water_mark() const noexcept {
    return high_water_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::size_t kPadding = (kCacheLineBytes - 1) / sizeof(T) + 1;

  [[nodiscard]] std::size_t ring_size() const noexcept { return capacity_ + 1; }
  [[nodiscard]] std::size_t occupancy(std::size_t write, std::size_t read) const noexcept {
    return write >= read ? write - read : write + ring_size() - read;
  }

  struct AlignedDelete {
    void operator()(T* p) const noexcept {
      ::operator delete (p, std::align_val_t{kCacheLineBytes});
    }
  };

  const std::size_t capacity_;
  const std::size_t slots_;
  std::unique_ptr<T, AlignedDelete> storage_;

  // Producer's line: its index and its cache of the consumer's.
  alignas(kCacheLineBytes) std::atomic<std::size_t> write_index_{0};
  std::size_t read_index_cache_ = 0;
  std::atomic<std::uint64_t> drops_{0};
  // Consumer's line.
  alignas(kCacheLineBytes) std::atomic<std::size_t> read_index_{0};
  std::size_t write_index_cache_ = 0;
  std::atomic<std::size_t> high_water_{0};
  // alignas makes sizeof a multiple of the line, so what follows this object starts on a
  // line of its own.
};

}  // namespace ddmr::rt
