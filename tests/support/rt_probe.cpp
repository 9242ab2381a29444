#include "rt_probe.hpp"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/resource.h>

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
  return {t_allocations, t_mutex_locks, static_cast<std::uint64_t>(usage.ru_minflt)};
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
