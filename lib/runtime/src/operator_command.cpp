#include "ddmr/runtime/operator_command.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::runtime {

const char* to_string(OperatorCommandKind k) noexcept {
  switch (k) {
    case OperatorCommandKind::kPause:
      return "pause";
    case OperatorCommandKind::kResume:
      return "resume";
    case OperatorCommandKind::kStop:
      return "stop";
    case OperatorCommandKind::kEStop:
      return "estop";
    case OperatorCommandKind::kReset:
      return "reset";
    case OperatorCommandKind::kHeartbeat:
      return "heartbeat";
    case OperatorCommandKind::kUnknown:
      return "unknown";
  }
  return "?";
}

const char* to_string(OperatorMode m) noexcept {
  switch (m) {
    case OperatorMode::kNormal:
      return "normal";
    case OperatorMode::kPaused:
      return "paused";
    case OperatorMode::kEStopped:
      return "e-stopped";
  }
  return "?";
}

const char* format_outcome(const CommandOutcome& o, char* out, std::size_t size) noexcept {
  if (o.deadman) {
    std::snprintf(out, size, "deadman: %s at t = %.2f s (cycle %llu, wall %llu.%09llu s)", o.text,
                  o.t_s, static_cast<unsigned long long>(o.cycle),
                  static_cast<unsigned long long>(o.applied_wall_ns / 1'000'000'000u),
                  static_cast<unsigned long long>(o.applied_wall_ns % 1'000'000'000u));
    return out;
  }
  // Arrival is stamped by the DDS reader; a command that arrived during the period that
  // took it was applied in that very period.
  const double after_ms =
      static_cast<double>(std::max<std::int64_t>(0, o.applied_ns - o.command.arrival_ns)) * 1e-6;
  // The sender is escaped where it enters (the DDS command reader); one that is not is
  // escaped here, so that the line is safe either way and never escaped twice.
  const std::string_view raw(o.command.sender, strnlen(o.command.sender, sizeof o.command.sender));
  char escaped[OperatorCommand::kSenderBytes];
  const std::string_view sender =
      text::is_escaped(raw) ? raw : text::escape_into(raw, escaped, sizeof escaped);
  std::snprintf(out, size,
                "%s seq=%u from \"%.*s\" %s (t = %.2f s, cycle %llu, %.1f ms after arrival)",
                to_string(o.command.kind), o.command.sequence, static_cast<int>(sender.size()),
                sender.data(), o.text, o.t_s, static_cast<unsigned long long>(o.cycle), after_ms);
  return out;
}

}  // namespace ddmr::runtime
