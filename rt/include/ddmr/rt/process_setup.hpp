#pragma once

// Process-wide real-time set-up: lock all memory (now and future) so the loop never takes
// a major page fault, keep malloc from returning memory to the OS, and optionally hold
// /dev/cpu_dma_latency at 0 so the CPU does not enter deep idle states. Start-up only.

#include <string>
#include <vector>

namespace ddmr::rt {

struct ProcessSetupConfig {
  bool lock_memory = true;
  bool hold_cpu_dma_latency = false;
};

class ProcessSetup {
 public:
  /// Applies the config. What the OS refuses is listed in warnings(), never thrown.
  explicit ProcessSetup(const ProcessSetupConfig& config);
  /// Releases /dev/cpu_dma_latency (closing it restores the default).
  ~ProcessSetup();
  ProcessSetup(const ProcessSetup&) = delete;
  ProcessSetup& operator=(const ProcessSetup&) = delete;

  [[nodiscard]] bool memory_locked() const noexcept { return memory_locked_; }
  [[nodiscard]] bool dma_latency_held() const noexcept { return dma_fd_ >= 0; }
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }

 private:
  bool memory_locked_ = false;
  int dma_fd_ = -1;
  std::vector<std::string> warnings_;
};

}  // namespace ddmr::rt
