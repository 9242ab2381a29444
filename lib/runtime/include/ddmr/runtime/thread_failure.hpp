#pragma once

// What ended a thread's body early: the first exception that escaped it, as one printable
// line, and when. A body run through guard() never lets an exception reach std::terminate,
// which would abort the whole process with the wheels at their last command; its owner
// decides instead what the failure means (the telemetry thread's: the run goes on without
// telemetry; the I/O thread's: the link is lost and the run stops safely).

#include <atomic>
#include <cstddef>
#include <exception>

namespace ddmr::runtime {

class ThreadFailure {
 public:
  static constexpr std::size_t kTextBytes = 256;

  /// Runs `body()`. True when it returned; false when an exception escaped it, which is then
  /// recorded (the first one only) with the time `now_s()` gives (e.g. the trajectory time).
  /// Allocates nothing of its own (the exception's text is copied, escaped, into a buffer).
  template <typename Body, typename Clock>
  bool guard(Body&& body, Clock&& now_s) noexcept {
    try {
      body();
      return true;
    } catch (const std::exception& e) {
      record(e.what(), now_s());
    } catch (...) {
      record("an exception that is not a std::exception", now_s());
    }
    return false;
  }

  /// Any thread.
  [[nodiscard]] bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  /// The exception's what(), escaped (ddmr::text: it may carry what a remote peer sent), or
  /// empty. Once failed() is true, or after the thread was joined.
  [[nodiscard]] const char* what() const noexcept { return text_; }
  /// The `now_s()` of the failure; negative while there is none.
  [[nodiscard]] double at_s() const noexcept { return at_s_; }

 private:
  void record(const char* what, double at_s) noexcept;

  char text_[kTextBytes] = {};
  double at_s_ = -1.0;
  std::atomic<bool> failed_{false};
};

}  // namespace ddmr::runtime
