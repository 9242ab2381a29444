#include "ddmr/telemetry/guarded_type.hpp"

namespace ddmr::telemetry {

namespace {
std::atomic<std::uint64_t> g_undecodable{0};
}  // namespace

std::uint64_t undecodable_samples() noexcept {
  return g_undecodable.load(std::memory_order_relaxed);
}

void count_undecodable_sample() noexcept {
  g_undecodable.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace ddmr::telemetry
