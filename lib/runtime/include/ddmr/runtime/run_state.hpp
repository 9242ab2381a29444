#pragma once

#include <cstdint>

namespace ddmr::runtime {

/// kHolding: the link was lost; the wheels are commanded to zero and the reference clock is
/// paused until frames flow again after a fresh handshake.
enum class RunState : std::uint8_t { kWaitingForSensor, kTracking, kHolding, kDone, kFault };
enum class Fault : std::uint8_t { kNone, kNoSensor, kLinkLost };

}  // namespace ddmr::runtime
