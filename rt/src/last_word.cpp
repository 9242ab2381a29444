#include "ddmr/rt/last_word.hpp"

#include <sys/poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>

namespace ddmr::rt {
namespace {

constexpr std::array<int, 5> kFatalSignals = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
/// Room for the handler's few frames and, with lazy binding, the dynamic linker resolving
/// write() on its first call.
constexpr std::size_t kAltStackBytes = 64 << 10;

// Everything the handler reads is a lock-free atomic: a plain object written by a thread
// the signal interrupted could be seen half written.
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
static_assert(std::atomic<std::uint8_t>::is_always_lock_free);
static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<bool>::is_always_lock_free);

struct Slot {
  std::atomic<int> fd{-1};
  std::atomic<std::uint32_t> length{0};
  std::array<std::atomic<std::uint8_t>, LastWord::kMaxBytes> bytes{};
};

// The seqlock over the two slots. 2g: slot g & 1 holds the last word, complete, and nothing
// is being written; 2g + 1: slot (g + 1) & 1 is being written, slot g & 1 still holds it.
// Either way the reader takes slot (state >> 1) & 1, which the writer touches again only
// from state 2g + 3 on.
Slot g_slots[2];
std::atomic<std::uint32_t> g_state{0};
std::atomic<bool> g_fired{false};
std::atomic<bool> g_installed{false};

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// Every byte, or as many as the port takes within the budget. Async-signal-safe.
void write_bounded(int fd, const std::uint8_t* p, std::size_t n) noexcept {
  const std::int64_t deadline = now_ns() + LastWord::kWriteBudgetNs;
  std::size_t done = 0;
  while (done < n) {
    const std::int64_t left_ns = deadline - now_ns();
    if (left_ns <= 0) {
      return;
    }
    const ssize_t w = ::write(fd, p + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
    } else if (w < 0 && errno == EAGAIN) {
      pollfd pfd{fd, POLLOUT, 0};
      (void)::poll(&pfd, 1, static_cast<int>(std::max<std::int64_t>(1, left_ns / 1'000'000)));
    } else if (!(w < 0 && errno == EINTR)) {
      return;  // the descriptor is gone: nothing more to say
    }
  }
}

extern "C" void on_fatal_signal(int sig) {
  g_fired.store(true, std::memory_order_relaxed);
  int fd = -1;
  std::uint8_t bytes[LastWord::kMaxBytes];
  const std::size_t n = LastWord::snapshot(fd, bytes);
  if (fd >= 0 && n > 0) {
    write_bounded(fd, bytes, n);
  }
  // Die of the signal itself: its exit status, its core dump. The signal is blocked while
  // this handler runs, so the raise is delivered, with the default action, as it returns
  // (a fault would also recur at the faulting instruction).
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  (void)sigaction(sig, &dfl, nullptr);
  (void)raise(sig);
}

}  // namespace

bool LastWord::install(std::string& error) {
  if (!g_installed.exchange(true)) {
    for (const int sig : kFatalSignals) {
      struct sigaction sa {};
      sa.sa_handler = on_fatal_signal;
      sigemptyset(&sa.sa_mask);
      // No SA_RESETHAND: a second thread faulting meanwhile runs the handler too (its bytes
      // go out again) instead of dying at once, before the first one has written them.
      sa.sa_flags = SA_ONSTACK;
      if (sigaction(sig, &sa, nullptr) != 0) {
        error = std::string("cannot install the last-word handler for ") + strsignal(sig) + ": " +
                std::strerror(errno);
        g_installed.store(false);
        return false;
      }
    }
  }
  thread_local std::unique_ptr<ThreadStack> stack;
  if (!stack) {
    stack = std::make_unique<ThreadStack>();
  }
  return true;
}

bool LastWord::publish(int fd, const std::uint8_t* bytes, std::size_t n) noexcept {
  if (n > kMaxBytes) {
    return false;
  }
  const std::uint32_t s = g_state.load(std::memory_order_relaxed);  // even: one writer
  Slot& slot = g_slots[((s >> 1) + 1) & 1];
  g_state.store(s + 1, std::memory_order_relaxed);
  // Every store of the slot is a release after the mark: a reader whose acquire load sees
  // any of them sees the mark too (no fence: ThreadSanitizer does not model fences).
  slot.fd.store(n > 0 ? fd : -1, std::memory_order_release);
  slot.length.store(static_cast<std::uint32_t>(n), std::memory_order_release);
  for (std::size_t i = 0; i < n; ++i) {
    slot.bytes[i].store(bytes[i], std::memory_order_release);
  }
  g_state.store(s + 2, std::memory_order_release);
  return true;
}

void LastWord::clear() noexcept {
  (void)publish(-1, nullptr, 0);
}

std::size_t LastWord::snapshot(int& fd, std::uint8_t* out) noexcept {
  // The writer laps a reader only by publishing twice during its copy of 96 bytes: a retry
  // or two is all it can take.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const std::uint32_t s1 = g_state.load(std::memory_order_acquire);
    const Slot& slot = g_slots[(s1 >> 1) & 1];
    // Acquire loads: the state read after them is at least the mark of any writer whose bytes
    // they saw.
    const int f = slot.fd.load(std::memory_order_acquire);
    const std::size_t n =
        std::min<std::size_t>(slot.length.load(std::memory_order_acquire), kMaxBytes);
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = slot.bytes[i].load(std::memory_order_acquire);
    }
    const std::uint32_t s2 = g_state.load(std::memory_order_relaxed);
    if (s2 - (s1 & ~1u) <= 2) {  // the slot was not started on again: the copy is whole
      fd = n > 0 ? f : -1;
      return n > 0 ? n : 0;
    }
  }
  fd = -1;
  return 0;
}

bool LastWord::fired() noexcept {
  return g_fired.load(std::memory_order_relaxed);
}

LastWord::ThreadStack::ThreadStack() {
  stack_t old{};
  if (sigaltstack(nullptr, &old) == 0 && (old.ss_flags & SS_DISABLE) == 0) {
    return;  // the thread has one already
  }
  const std::size_t bytes = std::max<std::size_t>(kAltStackBytes, MINSIGSTKSZ);
  memory_ = std::make_unique<std::byte[]>(bytes);  // zeroed: its pages are touched now
  stack_t ss{};
  ss.ss_sp = memory_.get();
  ss.ss_size = bytes;
  ss.ss_flags = 0;
  if (sigaltstack(&ss, nullptr) != 0) {
    memory_.reset();
  }
}

LastWord::ThreadStack::~ThreadStack() {
  if (memory_) {
    stack_t ss{};
    ss.ss_flags = SS_DISABLE;
    (void)sigaltstack(&ss, nullptr);
  }
}

}  // namespace ddmr::rt
