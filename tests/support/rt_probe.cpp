#include "rt_probe.hpp"

#include <dlfcn.h>
#include <linux/futex.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/select.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {

// Initial-exec TLS in the executable: reading these never allocates.
thread_local std::uint64_t t_allocations = 0;
thread_local std::uint64_t t_mutex_locks = 0;
thread_local std::uint64_t t_sleeps = 0;
thread_local std::uint64_t t_futex_waits = 0;
thread_local std::uint64_t t_other_syscalls = 0;

using SyscallFn = long (*)(long, ...);
using ReadFn = ssize_t (*)(int, void*, size_t);
using WriteFn = ssize_t (*)(int, const void*, size_t);
using PollFn = int (*)(pollfd*, nfds_t, int);
using PpollFn = int (*)(pollfd*, nfds_t, const timespec*, const sigset_t*);
using SelectFn = int (*)(int, fd_set*, fd_set*, fd_set*, timeval*);
using YieldFn = int (*)();
using IoctlFn = int (*)(int, unsigned long, ...);
using ClockSleepFn = int (*)(clockid_t, int, const timespec*, timespec*);
using SleepFn = int (*)(const timespec*, timespec*);

/// libc's definition of `name`, looked up once. Resolved before main (below), so that no
/// test thread pays for dlsym (which may allocate); looked up here too in case a static
/// initializer elsewhere makes the call first. No function-local static: its guard may
/// itself wait on a futex through syscall().
template <typename Fn>
Fn next_fn(std::atomic<Fn>& slot, const char* name) noexcept {
  Fn fn = slot.load(std::memory_order_acquire);
  if (fn == nullptr) {
    fn = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
    slot.store(fn, std::memory_order_release);
  }
  return fn;
}
std::atomic<SyscallFn> g_syscall{nullptr};
std::atomic<ReadFn> g_read{nullptr};
std::atomic<WriteFn> g_write{nullptr};
std::atomic<PollFn> g_poll{nullptr};
std::atomic<PpollFn> g_ppoll{nullptr};
std::atomic<SelectFn> g_select{nullptr};
std::atomic<YieldFn> g_yield{nullptr};
std::atomic<IoctlFn> g_ioctl{nullptr};
std::atomic<ClockSleepFn> g_clock_nanosleep{nullptr};
std::atomic<SleepFn> g_nanosleep{nullptr};
const bool g_syscalls_resolved =
    next_fn(g_syscall, "syscall") && next_fn(g_read, "read") && next_fn(g_write, "write") &&
    next_fn(g_poll, "poll") && next_fn(g_ppoll, "ppoll") && next_fn(g_select, "select") &&
    next_fn(g_yield, "sched_yield") && next_fn(g_ioctl, "ioctl") &&
    next_fn(g_clock_nanosleep, "clock_nanosleep") && next_fn(g_nanosleep, "nanosleep");

using LockFn = int (*)(pthread_mutex_t*);
LockFn real_lock() {
  static LockFn fn = reinterpret_cast<LockFn>(dlsym(RTLD_NEXT, "pthread_mutex_lock"));
  return fn;
}
LockFn real_trylock() {
  static LockFn fn = reinterpret_cast<LockFn>(dlsym(RTLD_NEXT, "pthread_mutex_trylock"));
  return fn;
}
// Resolve both before main, so that no test thread pays for dlsym.
const bool g_resolved = real_lock() != nullptr && real_trylock() != nullptr;

}  // namespace

namespace ddmr::test {

RtProbeCounts rt_probe_counts() noexcept {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return {t_allocations, t_mutex_locks,    static_cast<std::uint64_t>(usage.ru_minflt), t_sleeps,
          t_futex_waits, t_other_syscalls, static_cast<std::uint64_t>(usage.ru_nvcsw)};
}

}  // namespace ddmr::test

extern "C" {

void* malloc(std::size_t n) {
  ++t_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  ++t_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  ++t_allocations;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  ++t_allocations;
  *out = __libc_memalign(alignment, n);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* p) {
  __libc_free(p);
}

int pthread_mutex_lock(pthread_mutex_t* m) {
  ++t_mutex_locks;
  return real_lock()(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  ++t_mutex_locks;
  return real_trylock()(m);
}

long syscall(long number, ...) {
  va_list ap;
  va_start(ap, number);
  long a[6];
  for (long& x : a) {
    x = va_arg(ap, long);
  }
  va_end(ap);
  const int op = static_cast<int>(a[1]) & FUTEX_CMD_MASK;
  if (number == SYS_futex && (op == FUTEX_WAIT || op == FUTEX_WAIT_BITSET)) {
    ++t_futex_waits;
  } else {
    ++t_other_syscalls;
  }
  return next_fn(g_syscall, "syscall")(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}
ssize_t read(int fd, void* buf, size_t n) {
  ++t_other_syscalls;
  return next_fn(g_read, "read")(fd, buf, n);
}
ssize_t write(int fd, const void* buf, size_t n) {
  ++t_other_syscalls;
  return next_fn(g_write, "write")(fd, buf, n);
}
int poll(pollfd* fds, nfds_t n, int timeout_ms) {
  ++t_other_syscalls;
  return next_fn(g_poll, "poll")(fds, n, timeout_ms);
}
int ppoll(pollfd* fds, nfds_t n, const timespec* timeout, const sigset_t* mask) {
  ++t_other_syscalls;
  return next_fn(g_ppoll, "ppoll")(fds, n, timeout, mask);
}
int select(int n, fd_set* r, fd_set* w, fd_set* e, timeval* timeout) {
  ++t_other_syscalls;
  return next_fn(g_select, "select")(n, r, w, e, timeout);
}
int sched_yield() noexcept {
  ++t_other_syscalls;
  return next_fn(g_yield, "sched_yield")();
}
int ioctl(int fd, unsigned long request, ...) {
  va_list ap;
  va_start(ap, request);
  void* arg = va_arg(ap, void*);
  va_end(ap);
  ++t_other_syscalls;
  return next_fn(g_ioctl, "ioctl")(fd, request, arg);
}
int clock_nanosleep(clockid_t clock, int flags, const timespec* t, timespec* left) {
  ++t_sleeps;
  return next_fn(g_clock_nanosleep, "clock_nanosleep")(clock, flags, t, left);
}
int nanosleep(const timespec* t, timespec* left) {
  ++t_sleeps;
  return next_fn(g_nanosleep, "nanosleep")(t, left);
}

}  // extern "C"

// operator new goes through malloc above, but count it even if a library's new does not.
void* operator new(std::size_t n) {
  void* p = __libc_malloc(n == 0 ? 1 : n);
  ++t_allocations;
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  ++t_allocations;
  void* p = __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++t_allocations;
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++t_allocations;
  return __libc_malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept {
  __libc_free(p);
}
void operator delete[](void* p) noexcept {
  __libc_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  __libc_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  __libc_free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  __libc_free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  __libc_free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  __libc_free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  __libc_free(p);
}
