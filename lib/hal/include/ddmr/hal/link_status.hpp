#pragma once

// One snapshot of a link's state (connection, counters, the board's identity), for the status
// line, the run's final report and DDS: why a link is held is visible to the operator, not
// only that it is. Trivially copyable (it
// crosses an SPSC queue from the I/O thread to the telemetry thread); fixed-size text.

#include <cstdint>
#include <cstdio>

#include "ddmr/hal/link_counters.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::hal {

enum class LinkState : std::uint8_t {
  kConnecting,     ///< no port, or it went away: reopening
  kAwaitingHello,  ///< port open, no HELLO of the board's current boot yet
  kActive,         ///< reports are trusted
  kRefused,        ///< the board was refused (refusal says why)
};

[[nodiscard]] constexpr const char* to_string(LinkState s) noexcept {
  switch (s) {
    case LinkState::kConnecting:
      return "connecting";
    case LinkState::kAwaitingHello:
      return "awaiting HELLO";
    case LinkState::kActive:
      return "active";
    case LinkState::kRefused:
      return "refused";
  }
  return "?";
}

struct LinkStatus {
  static constexpr std::size_t kTextBytes = 160;
  std::int64_t taken_ns = 0;  ///< CLOCK_MONOTONIC of the snapshot
  // No health here: the control thread judges it (link_health.hpp) and publishes it with
  // each state sample.
  LinkState state = LinkState::kConnecting;
  LinkCounters counters;
  bool has_board = false;  ///< the board fields below are from an accepted HELLO
  std::uint8_t firmware_major = 0;
  std::uint8_t firmware_minor = 0;
  std::uint32_t boot_id = 0;
  std::uint32_t count_epoch = 0;
  std::uint8_t reset_cause = 0;  ///< protocol::ResetCause bits of the board's last start
  std::uint16_t board_status = 0;
  std::uint8_t board_fault = 0;
  /// Host-side: +1 each time the board's counts stopped being one series (SensorFrame's).
  std::uint32_t odometry_epoch = 0;
  // Printable as they are (set_text): they carry device paths from the config and are
  // printed on the status line, in the run's report and published as events.
  char last_error[kTextBytes] = {};      ///< open failure, hang-up, refusal
  char last_event[kTextBytes] = {};      ///< the board's last notable event
  char odometry_break[kTextBytes] = {};  ///< why the odometry epoch last changed
};

/// Copies a C string into a fixed field by the one rule for untrusted text
/// (ddmr/text/untrusted_text.hpp): escaped, cut at a whole escape. Real-time safe.
inline void set_text(char (&field)[LinkStatus::kTextBytes], const char* text) noexcept {
  (void)text::escape_into(text != nullptr ? text : "", field, sizeof field);
}

}  // namespace ddmr::hal
