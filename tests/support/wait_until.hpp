#pragma once

// A test's way to wait: poll a condition until it holds or a generous deadline passes, never
// a fixed sleep that a loaded machine outruns.

#include <chrono>
#include <thread>

namespace ddmr::test {

/// Polls `done` every 5 ms until it holds (true) or `limit` passes (false).
template <typename F>
bool wait_until(std::chrono::seconds limit, F done) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace ddmr::test
