#pragma once

// A last word on a fatal signal: bytes written to a descriptor from the signal handler of
// SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT, before the process dies of the signal. The
// serial link keeps a pre-encoded zero wheel command here with its port, so that a crash
// stops the motors at once instead of leaving them at the last command until the board's
// own command watchdog (200 ms) notices.
//
// The handler makes only async-signal-safe calls: it copies the published bytes, write()s
// them (partial writes and EINTR retried, EAGAIN waited for with poll(), 20 ms in all at
// most), then restores the signal's default action and raises it again, so that the exit
// status (and a core dump) are the signal's. It runs on an alternate signal stack, so that a
// stack overflow still runs it; the alternate stack is per thread (ThreadStack).
//
// Publishing is safe against a signal at any instant, on the publishing thread or another:
// two fixed buffers and one atomic word (a seqlock over the pair: the handler always reads
// the buffer that is not being written, and retries when the writer started on it again
// meanwhile). No allocation, no lock, no system call.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace ddmr::rt {

class LastWord {
 public:
  /// The longest last word (a whole protocol frame on the wire is at most 75 bytes).
  static constexpr std::size_t kMaxBytes = 96;
  /// The time the handler spends writing, at most (a port that takes nothing is given up).
  static constexpr std::int64_t kWriteBudgetNs = 20'000'000;

  /// Installs the handlers (once per process; later calls only add the calling thread's
  /// alternate stack if it has none). False with a one-line `error` when the OS refuses.
  /// Start-up only (allocates the calling thread's alternate stack).
  static bool install(std::string& error);

  /// Publishes `n` bytes to be written to `fd` on a fatal signal, replacing the previous
  /// last word. n > kMaxBytes is refused (false, nothing changes). One publishing thread at
  /// a time. Real-time safe: no allocation, lock or system call.
  static bool publish(int fd, const std::uint8_t* bytes, std::size_t n) noexcept;
  /// No last word (call before closing its descriptor). Real-time safe.
  static void clear() noexcept;

  /// What the handler would write now: the bytes into `out` (kMaxBytes), their count, and
  /// `fd` (-1 and 0 when there is no last word). Async-signal-safe; for tests too.
  static std::size_t snapshot(int& fd, std::uint8_t* out) noexcept;

  /// True once a fatal signal's handler has started: whoever writes to the same descriptor
  /// stops, so that nothing it sends lands after the last word. Any thread; real-time safe.
  [[nodiscard]] static bool fired() noexcept;

  /// The calling thread's alternate signal stack, for as long as this lives (the kernel
  /// gives a new thread none). Construct it first thing in each thread's body. Start-up
  /// only (allocates); a thread that has one already keeps it and this does nothing.
  class ThreadStack {
   public:
    ThreadStack();
    ~ThreadStack();
    ThreadStack(const ThreadStack&) = delete;
    ThreadStack& operator=(const ThreadStack&) = delete;
    [[nodiscard]] bool active() const noexcept { return memory_ != nullptr; }

   private:
    std::unique_ptr<std::byte[]> memory_;
  };
};

}  // namespace ddmr::rt
