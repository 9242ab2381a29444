#pragma once

// Where the telemetry thread sends what it reads from the control thread, besides the CSV
// log: the DDS publisher (lib/telemetry), or a test double. Called on the telemetry thread
// only, never on the control thread. Implementations must not block for long: drop and
// count instead.

#include <cstdint>
#include <string>

#include "ddmr/runtime/loop_report.hpp"
#include "ddmr/runtime/operator_command.hpp"
#include "ddmr/runtime/state_sample.hpp"

namespace ddmr::runtime {

enum class EventKind : std::uint8_t {
  kStart = 0,
  kCompleted = 1,
  kStopped = 2,
  kFault = 3,
  kLinkLost = 4,
  kLinkRestored = 5,
  kEstimateLost = 6,        ///< a fault: the motion was not measured (docs/protocol.md)
  kBoardEvent = 7,          ///< the board restarted, was accepted, ... (LinkStatus::last_event)
  kLinkError = 8,           ///< the link's last error changed (a refusal, a hang-up, ...)
  kCommand = 9,             ///< an operator command was accepted (its acknowledgement)
  kCommandRefused = 10,     ///< an operator command was refused, with the reason
  kDeadman = 11,            ///< the deadman tripped (or the first heartbeat started the run)
  kEstimateDegraded = 12,   ///< the sensors disagree beyond their noise (the reason in the text)
  kEstimateRecovered = 13,  ///< the estimate's health is ok again
};

[[nodiscard]] const char* to_string(EventKind k) noexcept;

class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  /// A robot-state sample, already decimated to the telemetry rate. `progress` is 0..1.
  virtual void on_state(const StateSample& sample, double progress) = 0;
  /// Loop statistics, about once a second.
  virtual void on_loop_stats(const LoopReport& report) = 0;
  virtual void on_event(EventKind kind, const std::string& text) = 0;
  /// An operator command's answer (kCommand, kCommandRefused, kDeadman): by default an event;
  /// a sink that can name the command (its writer and number) overrides it.
  virtual void on_command_outcome(const CommandOutcome& /*outcome*/, EventKind kind,
                                  const std::string& text) {
    on_event(kind, text);
  }
  /// Samples the sink could not send (a slow transport), for the loop statistics.
  [[nodiscard]] virtual std::uint64_t dropped() const noexcept = 0;
  /// Samples the sink received and refused (a malformed or forged command), for the summary.
  [[nodiscard]] virtual std::uint64_t rejected() const noexcept { return 0; }
};

}  // namespace ddmr::runtime
