#include "ddmr/telemetry/wire_enums.hpp"

namespace ddmr::telemetry {

RunState to_wire(runtime::RunState s) noexcept {
  switch (s) {
    case runtime::RunState::kWaitingForSensor:
      return RUN_STATE_WAITING;
    case runtime::RunState::kTracking:
      return RUN_STATE_TRACKING;
    case runtime::RunState::kHolding:
      return RUN_STATE_HOLDING;
    case runtime::RunState::kDone:
      return RUN_STATE_DONE;
    case runtime::RunState::kFault:
      return RUN_STATE_FAULT;
    case runtime::RunState::kPaused:
      return RUN_STATE_PAUSED;
    case runtime::RunState::kEStopped:
      return RUN_STATE_ESTOPPED;
  }
  return RUN_STATE_FAULT;
}

RunState run_state_to_wire(std::uint8_t run_state) noexcept {
  return to_wire(static_cast<runtime::RunState>(run_state));
}

RunState run_state_to_wire(const runtime::StateSample& s) noexcept {
  if (s.final && s.stop_requested &&
      s.run_state == static_cast<std::uint8_t>(runtime::RunState::kDone)) {
    return RUN_STATE_STOPPED;
  }
  return run_state_to_wire(s.run_state);
}

LinkHealth to_wire(hal::LinkHealth h) noexcept {
  switch (h) {
    case hal::LinkHealth::kOk:
      return LINK_HEALTH_OK;
    case hal::LinkHealth::kDegraded:
      return LINK_HEALTH_DEGRADED;
    case hal::LinkHealth::kLost:
      return LINK_HEALTH_LOST;
  }
  return LINK_HEALTH_LOST;
}

EventKind to_wire(runtime::EventKind k) noexcept {
  switch (k) {
    case runtime::EventKind::kStart:
      return EVENT_KIND_START;
    case runtime::EventKind::kCompleted:
      return EVENT_KIND_COMPLETED;
    case runtime::EventKind::kStopped:
      return EVENT_KIND_STOPPED;
    case runtime::EventKind::kFault:
      return EVENT_KIND_FAULT;
    case runtime::EventKind::kLinkLost:
      return EVENT_KIND_LINK_LOST;
    case runtime::EventKind::kLinkRestored:
      return EVENT_KIND_LINK_RESTORED;
    case runtime::EventKind::kEstimateLost:
      return EVENT_KIND_ESTIMATE_LOST;
    case runtime::EventKind::kBoardEvent:
      return EVENT_KIND_BOARD;
    case runtime::EventKind::kLinkError:
      return EVENT_KIND_LINK_ERROR;
    case runtime::EventKind::kCommand:
      return EVENT_KIND_COMMAND;
    case runtime::EventKind::kCommandRefused:
      return EVENT_KIND_COMMAND_REFUSED;
    case runtime::EventKind::kDeadman:
      return EVENT_KIND_DEADMAN;
    case runtime::EventKind::kEstimateDegraded:
      return EVENT_KIND_ESTIMATE_DEGRADED;
    case runtime::EventKind::kEstimateRecovered:
      return EVENT_KIND_ESTIMATE_RECOVERED;
  }
  return EVENT_KIND_FAULT;
}

LinkState to_wire(hal::LinkState s) noexcept {
  switch (s) {
    case hal::LinkState::kConnecting:
      return LINK_STATE_CONNECTING;
    case hal::LinkState::kAwaitingHello:
      return LINK_STATE_AWAITING_HELLO;
    case hal::LinkState::kActive:
      return LINK_STATE_ACTIVE;
    case hal::LinkState::kRefused:
      return LINK_STATE_REFUSED;
  }
  return LINK_STATE_REFUSED;
}

const char* to_string(RunState s) noexcept {
  switch (s) {
    case RUN_STATE_WAITING:
      return "waiting";
    case RUN_STATE_TRACKING:
      return "tracking";
    case RUN_STATE_HOLDING:
      return "holding";
    case RUN_STATE_DONE:
      return "done";
    case RUN_STATE_FAULT:
      return "fault";
    case RUN_STATE_PAUSED:
      return "paused";
    case RUN_STATE_ESTOPPED:
      return "e-stopped";
    case RUN_STATE_STOPPED:
      return "stopped";
  }
  return "?";
}

const char* to_string(LinkHealth h) noexcept {
  switch (h) {
    case LINK_HEALTH_OK:
      return "ok";
    case LINK_HEALTH_DEGRADED:
      return "degraded";
    case LINK_HEALTH_LOST:
      return "lost";
  }
  return "?";
}

const char* to_string(EventKind k) noexcept {
  switch (k) {
    case EVENT_KIND_START:
      return "start";
    case EVENT_KIND_COMPLETED:
      return "completed";
    case EVENT_KIND_STOPPED:
      return "stopped";
    case EVENT_KIND_FAULT:
      return "fault";
    case EVENT_KIND_LINK_LOST:
      return "link lost";
    case EVENT_KIND_LINK_RESTORED:
      return "link restored";
    case EVENT_KIND_ESTIMATE_LOST:
      return "estimate lost";
    case EVENT_KIND_BOARD:
      return "board";
    case EVENT_KIND_LINK_ERROR:
      return "link error";
    case EVENT_KIND_COMMAND:
      return "command";
    case EVENT_KIND_COMMAND_REFUSED:
      return "command refused";
    case EVENT_KIND_DEADMAN:
      return "deadman";
    case EVENT_KIND_ESTIMATE_DEGRADED:
      return "estimate degraded";
    case EVENT_KIND_ESTIMATE_RECOVERED:
      return "estimate recovered";
  }
  return "?";
}

const char* to_string(LinkState s) noexcept {
  switch (s) {
    case LINK_STATE_CONNECTING:
      return "connecting";
    case LINK_STATE_AWAITING_HELLO:
      return "awaiting HELLO";
    case LINK_STATE_ACTIVE:
      return "active";
    case LINK_STATE_REFUSED:
      return "refused";
  }
  return "?";
}

}  // namespace ddmr::telemetry
