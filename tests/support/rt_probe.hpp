#pragma once

// Counts, per thread, what a real-time loop must not do: heap allocations (every operator
// new and malloc-family call), mutex locks, and minor page faults. Link rt_probe.cpp into
// a test executable: it replaces operator new/delete and interposes malloc and
// pthread_mutex_lock for the whole process, counting on the calling thread only.

#include <cstdint>

namespace ddmr::test {

struct RtProbeCounts {
  std::uint64_t allocations = 0;   ///< operator new + malloc/calloc/realloc/aligned allocs
  std::uint64_t mutex_locks = 0;   ///< pthread_mutex_lock/trylock (std::mutex goes through it)
  std::uint64_t minor_faults = 0;  ///< getrusage(RUSAGE_THREAD).ru_minflt
};

/// The calling thread's counts so far. Real-time safe (no allocation, no locks).
[[nodiscard]] RtProbeCounts rt_probe_counts() noexcept;

}  // namespace ddmr::test
