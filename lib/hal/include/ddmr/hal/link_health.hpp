#pragma once

#include <cstdint>
#include <string_view>

namespace ddmr::hal {

/// Judged by the age of the newest sensor frame.
enum class LinkHealth : std::uint8_t { kOk, kDegraded, kLost };

struct LinkHealthThresholds {
  std::int64_t degraded_after_ns = 50'000'000;  ///< a few missed reports
  std::int64_t lost_after_ns = 250'000'000;     ///< the controller commands zero and faults
};

/// Real-time safe.
[[nodiscard]] constexpr LinkHealth classify_link(std::int64_t frame_age_ns,
                                                 const LinkHealthThresholds& t) noexcept {
  if (frame_age_ns >= t.lost_after_ns) {
    return LinkHealth::kLost;
  }
  return frame_age_ns >= t.degraded_after_ns ? LinkHealth::kDegraded : LinkHealth::kOk;
}

/// Health from the CLOCK_MONOTONIC time of the newest frame (0: none yet, so lost).
/// Real-time safe.
[[nodiscard]] constexpr LinkHealth health_from_last_frame(std::int64_t last_frame_ns,
                                                          std::int64_t now_ns,
                                                          const LinkHealthThresholds& t) noexcept {
  return classify_link(last_frame_ns == 0 ? t.lost_after_ns : now_ns - last_frame_ns, t);
}

[[nodiscard]] constexpr std::string_view to_string(LinkHealth h) noexcept {
  switch (h) {
    case LinkHealth::kOk:
      return "ok";
    case LinkHealth::kDegraded:
      return "degraded";
    case LinkHealth::kLost:
      return "lost";
  }
  return "?";
}

/// Counters every backend keeps (the serial backend fills all of them).
struct LinkCounters {
  std::uint64_t frames_ok = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t cobs_errors = 0;
  std::uint64_t sequence_gaps = 0;
  std::uint64_t oversize_frames = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t bad_length = 0;       ///< a frame whose length field disagrees with its size
  std::uint64_t dropped_reports = 0;  ///< valid reports not trusted (unknown boot, refused)
  std::uint64_t board_restarts = 0;   ///< the board started again during the run
  std::uint64_t hello_requests = 0;
  std::uint64_t commands_expired = 0;  ///< simulated board: its 200 ms command watchdog fired
};

}  // namespace ddmr::hal
