#pragma once

// A remote operator's command to a running robot (`ddmr ctl`, docs/security.md), as the
// DDS side hands it to the control thread through an SPSC queue, and what the control
// thread answers. Both trivially copyable: the hand-over allocates nothing.

#include <array>
#include <cstddef>
#include <cstdint>

namespace ddmr::runtime {

/// kHeartbeat: the operator is present (the deadman, run.operator_heartbeat_s). kUnknown: a
/// kind outside the wire's enum (another version's, or forged): never acted on, always
/// refused in an acknowledgement, so that its sender learns it instead of timing out.
enum class OperatorCommandKind : std::uint8_t {
  kPause,
  kResume,
  kStop,
  kEStop,
  kReset,
  kHeartbeat,
  kUnknown
};

/// "pause", "resume", "stop", "estop", "reset", "heartbeat", "unknown".
[[nodiscard]] const char* to_string(OperatorCommandKind k) noexcept;

struct OperatorCommand {
  static constexpr std::size_t kSenderBytes = 160;
  OperatorCommandKind kind = OperatorCommandKind::kHeartbeat;
  std::uint32_t sequence = 0;         ///< the sender's, echoed in the acknowledgement
  std::int64_t arrival_ns = 0;        ///< CLOCK_MONOTONIC when the DDS reader took it
  std::uint64_t arrival_wall_ns = 0;  ///< CLOCK_REALTIME at the same moment (for the ack)
  /// Who sent it: the certificate's subject when secured, else the unauthenticated
  /// participant name; already escaped (ddmr/text/untrusted_text.hpp). NUL-terminated.
  char sender[kSenderBytes] = {};
  /// Whether `sender` was authenticated by DDS Security (a secured domain). On an unsecured
  /// domain anyone can send anything: run.unsecured_commands says what is taken from anyone.
  bool authenticated = false;
  /// The GUID of the DDS writer that sent it: the acknowledgement names it with `sequence`,
  /// so that the sender matches its answer by (writer, number), never by text.
  std::array<std::uint8_t, 16> writer_guid{};
};

/// kPaused: zero command and the reference clock held, until resume (also after a deadman
/// trip). kEStopped: the same, latched: only reset leaves it (to kPaused), so that a
/// resume is always a second, deliberate command.
enum class OperatorMode : std::uint8_t { kNormal, kPaused, kEStopped };

[[nodiscard]] const char* to_string(OperatorMode m) noexcept;  ///< "normal", "paused", "e-stopped"

struct CommandOutcome {
  OperatorCommand command;
  bool accepted = false;
  bool deadman = false;  ///< not an answer to a command: the deadman tripped (or released)
  /// Why it was refused, or what it did: a string literal (no allocation).
  const char* text = "";
  OperatorMode mode = OperatorMode::kNormal;  ///< after the command
  std::int64_t applied_ns = 0;                ///< the wake time of the period that applied it
  std::uint64_t applied_wall_ns = 0;          ///< CLOCK_REALTIME when it was applied
  double t_s = 0.0;                           ///< trajectory time then
  std::uint64_t cycle = 0;
};

/// One line for the events topic and stderr, e.g. `estop seq=7 from "CN=op" accepted at
/// t = 2.41 s (1.2 ms after arrival): wheels held at zero until reset`. Not real-time safe
/// (snprintf): the telemetry thread formats it. Returns `out`.
const char* format_outcome(const CommandOutcome& o, char* out, std::size_t size) noexcept;

}  // namespace ddmr::runtime
