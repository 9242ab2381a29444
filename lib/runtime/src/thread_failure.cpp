#include "ddmr/runtime/thread_failure.hpp"

#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::runtime {

void ThreadFailure::record(const char* what, double at_s) noexcept {
  if (failed_.load(std::memory_order_relaxed)) {
    return;  // the first failure is the one that says what happened
  }
  text::escape_into(what != nullptr ? what : "", text_, sizeof text_);
  at_s_ = at_s;
  failed_.store(true, std::memory_order_release);
}

}  // namespace ddmr::runtime
