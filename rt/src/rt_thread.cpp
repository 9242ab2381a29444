#include "ddmr/rt/rt_thread.hpp"

#include <alloca.h>
#include <sched.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace ddmr::rt {

namespace {

struct Start {
  std::function<void()> body;
  std::size_t prefault_bytes = 0;
  std::string name;
};

void* trampoline(void* arg) {
  std::unique_ptr<Start> start(static_cast<Start*>(arg));
  pthread_setname_np(pthread_self(), start->name.substr(0, 15).c_str());
  prefault_stack(start->prefault_bytes);
  start->body();
  return nullptr;
}

std::string errno_text(int err) {
  return std::string(std::strerror(err));
}

}  // namespace

void prefault_stack(std::size_t bytes) noexcept {
  auto* p = static_cast<volatile char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) {
    p[i] = 0;
  }
  asm volatile("" : : "r"(p) : "memory");
}

RtThread::RtThread(const ThreadSpec& spec, std::function<void()> body, bool require_rt) {
  auto start = std::make_unique<Start>();
  start->body = std::move(body);
  start->prefault_bytes =
      spec.prefault_bytes < spec.stack_bytes ? spec.prefault_bytes : spec.stack_bytes / 2;
  start->name = spec.name;

  const bool want_fifo = spec.policy == SchedPolicy::kFifo;
  std::string warning;
  for (int attempt = 0; attempt < 3; ++attempt) {
    // attempt 0: everything asked for; 1: no SCHED_FIFO; 2: no pinning either.
    const bool fifo = want_fifo && attempt == 0;
    const bool pin = spec.cpu >= 0 && attempt < 2;
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, spec.stack_bytes);
    if (fifo) {
      pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
      pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
      sched_param param{};
      param.sched_priority = spec.priority;
      pthread_attr_setschedparam(&attr, &param);
    }
    if (pin) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(spec.cpu, &set);
      pthread_attr_setaffinity_np(&attr, sizeof set, &set);
    }
    const int err = pthread_create(&thread_, &attr, trampoline, start.get());
    pthread_attr_destroy(&attr);
    if (err == 0) {
      start.release();  // owned by the thread now
      joinable_ = true;
      report_.realtime = fifo;
      report_.pinned = pin;
      report_.warning = warning;
      return;
    }
    if (fifo && (err == EPERM || err == EINVAL)) {
      warning = "thread '" + spec.name + "': SCHED_FIFO priority " + std::to_string(spec.priority) +
                " refused (" + errno_text(err) +
                "; needs root, CAP_SYS_NICE or RLIMIT_RTPRIO >= priority); running at normal "
                "priority";
      if (require_rt) {
        throw RtError(warning.substr(0, warning.find("; running")));
      }
      continue;
    }
    if (pin && err == EINVAL) {
      warning += (warning.empty() ? "" : "; ") + std::string("thread '") + spec.name + "': CPU " +
                 std::to_string(spec.cpu) + " is not available; not pinned";
      continue;
    }
    throw RtError("cannot start thread '" + spec.name + "': " + errno_text(err));
  }
  throw RtError("cannot start thread '" + spec.name + "'");
}

RtThread::~RtThread() {
  join();
}

void RtThread::join() {
  if (joinable_) {
    pthread_join(thread_, nullptr);
    joinable_ = false;
  }
}

}  // namespace ddmr::rt
