#include "ddmr/rt/process_setup.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ddmr::rt {

ProcessSetup::ProcessSetup(const ProcessSetupConfig& config) {
  if (config.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      memory_locked_ = true;
    } else {
      warnings_.push_back(std::string("mlockall refused (") + std::strerror(errno) +
                          "; needs root, CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK)");
    }
#if defined(__GLIBC__)
    // Freed memory stays in the heap, and large blocks come from it rather than from
    // fresh mmap()s: a free() or malloc() at run time then cannot fault in or unmap pages.
    mallopt(M_TRIM_THRESHOLD, -1);
    mallopt(M_MMAP_MAX, 0);
#endif
  }
  if (config.hold_cpu_dma_latency) {
    dma_fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t zero = 0;
    if (dma_fd_ < 0 || write(dma_fd_, &zero, sizeof zero) != static_cast<ssize_t>(sizeof zero)) {
      warnings_.push_back(std::string("/dev/cpu_dma_latency not held (") + std::strerror(errno) +
                          ")");
      if (dma_fd_ >= 0) {
        close(dma_fd_);
        dma_fd_ = -1;
      }
    }
  }
}

ProcessSetup::~ProcessSetup() {
  if (dma_fd_ >= 0) {
    close(dma_fd_);
  }
}

}  // namespace ddmr::rt
