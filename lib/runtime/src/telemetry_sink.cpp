#include "ddmr/runtime/telemetry_sink.hpp"

namespace ddmr::runtime {

const char* to_string(EventKind k) noexcept {
  switch (k) {
    case EventKind::kStart:
      return "start";
    case EventKind::kCompleted:
      return "completed";
    case EventKind::kStopped:
      return "stopped";
    case EventKind::kFault:
      return "fault";
    case EventKind::kLinkLost:
      return "link lost";
    case EventKind::kLinkRestored:
      return "link restored";
    case EventKind::kEstimateLost:
      return "estimate lost";
    case EventKind::kBoardEvent:
      return "board";
    case EventKind::kLinkError:
      return "link error";
    case EventKind::kCommand:
      return "command";
    case EventKind::kCommandRefused:
      return "command refused";
    case EventKind::kDeadman:
      return "deadman";
    case EventKind::kEstimateDegraded:
      return "estimate degraded";
    case EventKind::kEstimateRecovered:
      return "estimate recovered";
  }
  return "?";
}

}  // namespace ddmr::runtime
