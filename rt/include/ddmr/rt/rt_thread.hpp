#pragma once

// A thread started from a spec: name, scheduling policy and priority, CPU affinity, and a
// stack that is allocated at start and prefaulted, so that the loop never takes a page
// fault growing it. Start-up only (allocates, makes system calls).

#include <pthread.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace ddmr::rt {

enum class SchedPolicy { kOther, kFifo };

struct ThreadSpec {
  std::string name = "ddmr";  ///< at most 15 characters are kept (Linux limit)
  SchedPolicy policy = SchedPolicy::kOther;
  int priority = 0;  ///< 1..99 for SCHED_FIFO
  int cpu = -1;      ///< pin to this CPU; -1 = any
  std::size_t stack_bytes = 1 << 20;
  std::size_t prefault_bytes = 256 << 10;  ///< touched at start; < stack_bytes
};

/// What the OS granted. `warning` is empty when everything asked for was granted.
struct ThreadStartReport {
  bool realtime = false;  ///< running under SCHED_FIFO
  bool pinned = false;
  std::string warning;
};

/// Thrown by RtThread when `require_rt` is set and the OS refuses real-time scheduling, or
/// when a thread cannot be created at all.
class RtError : public std::runtime_error {
 public:
  explicit RtError(const std::string& what) : std::runtime_error(what) {}
};

class RtThread {
 public:
  /// Starts `body` on a new thread. If SCHED_FIFO is refused (no CAP_SYS_NICE, or
  /// RLIMIT_RTPRIO below the priority) the thread runs at normal priority and the report
  /// says why, unless `require_rt`, which throws RtError instead.
  RtThread(const ThreadSpec& spec, std::function<void()> body, bool require_rt);
  ~RtThread();
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;

  void join();
  [[nodiscard]] const ThreadStartReport& report() const noexcept { return report_; }

 private:
  pthread_t thread_{};
  bool joinable_ = false;
  ThreadStartReport report_;
};

/// Touches `bytes` of the calling thread's stack, so that those pages are mapped (and,
/// under mlockall(MCL_FUTURE), locked) before the real-time loop starts.
void prefault_stack(std::size_t bytes) noexcept;

}  // namespace ddmr::rt
