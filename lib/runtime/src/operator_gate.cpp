#include "ddmr/runtime/operator_gate.hpp"

#include <algorithm>

namespace ddmr::runtime {

bool OperatorGate::apply(const OperatorCommand& c, std::int64_t now_ns,
                         CommandOutcome& out) noexcept {
  out = {};
  out.command = c;
  out.applied_ns = now_ns;
  auto answer = [&](bool accepted, const char* text) {
    out.accepted = accepted;
    out.text = text;
    out.mode = mode_;
    return true;
  };
  // An unsecured domain's sender may stop the robot, not restart it (run.unsecured_commands).
  const bool restricted = !c.authenticated && unsecured_ == UnsecuredCommands::kStopOnly;
  switch (c.kind) {
    case OperatorCommandKind::kHeartbeat:
      if (restricted) {
        if (heartbeat_timeout_ns_ <= 0 || told_ignored_heartbeat_) {
          return false;
        }
        told_ignored_heartbeat_ = true;
        return answer(false,
                      "refused: heartbeat from an unauthenticated sender on an unsecured domain "
                      "(run.unsecured_commands: stop_only): not counted by the deadman");
      }
      last_heartbeat_ns_ =
          have_heartbeat_ ? std::max(last_heartbeat_ns_, c.arrival_ns) : c.arrival_ns;
      have_heartbeat_ = true;
      if (awaiting_operator_) {
        awaiting_operator_ = false;
        out.deadman = true;
        return answer(true, "first operator heartbeat: the run starts");
      }
      return false;
    case OperatorCommandKind::kPause:
      if (mode_ == OperatorMode::kEStopped) {
        return answer(false, "refused: e-stopped (reset first)");
      }
      if (mode_ == OperatorMode::kPaused) {
        return answer(false, "refused: already paused");
      }
      mode_ = OperatorMode::kPaused;
      return answer(true, "accepted: wheels held at zero, the reference paused");
    case OperatorCommandKind::kResume:
      if (restricted) {
        return answer(false,
                      "refused: resume from an unauthenticated sender on an unsecured domain "
                      "(run.unsecured_commands: stop_only)");
      }
      if (mode_ == OperatorMode::kEStopped) {
        return answer(false, "refused: the e-stop is latched (reset, then resume)");
      }
      if (mode_ == OperatorMode::kNormal) {
        return answer(false, "refused: not paused");
      }
      if (!heartbeat_fresh(now_ns)) {
        return answer(false, "refused: no operator heartbeat within run.operator_heartbeat_s");
      }
      mode_ = OperatorMode::kNormal;
      return answer(true, "accepted: tracking resumed");
    case OperatorCommandKind::kEStop: {
      const bool again = mode_ == OperatorMode::kEStopped;
      mode_ = OperatorMode::kEStopped;
      return answer(true, again ? "accepted: already e-stopped"
                                : "accepted: wheels at zero, latched until reset");
    }
    case OperatorCommandKind::kReset:
      if (restricted) {
        return answer(false,
                      "refused: reset from an unauthenticated sender on an unsecured domain "
                      "(run.unsecured_commands: stop_only)");
      }
      if (mode_ != OperatorMode::kEStopped) {
        return answer(false, "refused: not e-stopped");
      }
      mode_ = OperatorMode::kPaused;
      return answer(true, "accepted: e-stop released, paused (resume to continue)");
    case OperatorCommandKind::kStop:
      stop_ = true;
      return answer(true, "accepted: the run ends (safe stop)");
    case OperatorCommandKind::kUnknown:
      return answer(false, "refused: unknown command kind (not in this robot's protocol)");
  }
  return answer(false, "refused: unknown command");
}

bool OperatorGate::check_deadman(std::int64_t now_ns, CommandOutcome& out) noexcept {
  if (heartbeat_timeout_ns_ <= 0 || awaiting_operator_ || mode_ != OperatorMode::kNormal ||
      heartbeat_fresh(now_ns)) {
    return false;
  }
  mode_ = OperatorMode::kPaused;
  out = {};
  out.command.kind = OperatorCommandKind::kHeartbeat;
  out.deadman = true;
  out.accepted = false;
  out.text = "no operator heartbeat within run.operator_heartbeat_s: holding until resume";
  out.mode = mode_;
  out.applied_ns = now_ns;
  return true;
}

}  // namespace ddmr::runtime
