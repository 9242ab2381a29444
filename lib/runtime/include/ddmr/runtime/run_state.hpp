#pragma once

#include <cstdint>

namespace ddmr::runtime {

/// kHolding: the link was lost; the wheels are commanded to zero and the reference clock is
/// paused until frames flow again after a fresh handshake. kPaused, kEStopped: held the same
/// way by the operator (operator_gate.hpp); appended, so that the older values keep theirs.
enum class RunState : std::uint8_t {
  kWaitingForSensor,
  kTracking,
  kHolding,
  kDone,
  kFault,
  kPaused,
  kEStopped
};
/// kEstimateLost: the board's counts broke (a power loss, a reset while the wheels turned),
/// so the robot moved in a way nothing measured, or the filter's estimate health is lost
/// (estimation::EstimateLevel::kLost); the run stops rather than steer from a pose it does
/// not know. kLinkRefused: the board on the link was refused (its HELLO disagrees
/// with the configuration). kMotorFault: the board reported a motor fault.
enum class Fault : std::uint8_t {
  kNone,
  kNoSensor,
  kLinkLost,
  kEstimateLost,
  kLinkRefused,
  kMotorFault
};

/// One clause for messages: "the sensor link was lost and not back within run.max_outage_s".
[[nodiscard]] constexpr const char* describe(Fault f) noexcept {
  switch (f) {
    case Fault::kNone:
      return "no fault";
    case Fault::kNoSensor:
      return "no sensor frame at start";
    case Fault::kLinkLost:
      return "the sensor link was lost and not back within run.max_outage_s";
    case Fault::kEstimateLost:
      return "the estimate was lost: the robot moved while its encoders were not counted, or "
             "the filter's position uncertainty passed estimator.health.lost_position_m";
    case Fault::kLinkRefused:
      return "the board on the link was refused";
    case Fault::kMotorFault:
      return "the board reported a motor fault";
  }
  return "unknown fault";
}

}  // namespace ddmr::runtime
