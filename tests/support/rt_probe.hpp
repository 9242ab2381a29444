#pragma once

// Counts, per thread, what a real-time loop must not do: heap allocations (every operator
// new and malloc-family call), mutex locks, minor page faults, and system calls: the sleeps
// and futex waits a loop is built on, counted apart from every other call. Link
// rt_probe.cpp into a test executable: it replaces operator new/delete and interposes
// malloc, pthread_mutex_lock, syscall() and the libc wrappers of the blocking and I/O calls
// (read, write, poll, ppoll, select, sched_yield, ioctl, clock_nanosleep, nanosleep) for
// the whole process, counting on the calling thread only. (clock_gettime is a vDSO call,
// no system call, and is not counted.)

#include <cstdint>

namespace ddmr::test {

struct RtProbeCounts {
  std::uint64_t allocations = 0;   ///< operator new + malloc/calloc/realloc/aligned allocs
  std::uint64_t mutex_locks = 0;   ///< pthread_mutex_lock/trylock (std::mutex goes through it)
  std::uint64_t minor_faults = 0;  ///< getrusage(RUSAGE_THREAD).ru_minflt
  std::uint64_t sleeps = 0;        ///< clock_nanosleep, nanosleep
  std::uint64_t futex_waits = 0;   ///< syscall(SYS_futex, FUTEX_WAIT or FUTEX_WAIT_BITSET)
  /// Every other interposed call: syscall() with anything but a futex wait (a FUTEX_WAKE
  /// too), read, write, poll, ppoll, select, sched_yield, ioctl.
  std::uint64_t other_syscalls = 0;
  std::uint64_t voluntary_switches = 0;  ///< getrusage(RUSAGE_THREAD).ru_nvcsw
};

/// The calling thread's counts so far. Real-time safe (no allocation, no locks).
[[nodiscard]] RtProbeCounts rt_probe_counts() noexcept;

}  // namespace ddmr::test
