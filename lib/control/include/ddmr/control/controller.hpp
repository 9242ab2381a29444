#pragma once

// The interface every tracking controller implements. A controller maps the desired
// pose and twist and the estimated pose to a body twist command.

#include <string_view>

#include "ddmr/control/gain_schedule.hpp"
#include "ddmr/kinematics/pose.hpp"
#include "ddmr/kinematics/tracking_error.hpp"

namespace ddmr::control {

struct ControllerInput {
  kinematics::Pose2 desired;
  kinematics::Twist desired_twist;
  kinematics::Pose2 estimate;
  double dt_s = 0.0;  ///< the measured period since the previous step
};

struct ControllerOutput {
  kinematics::Twist command;
  kinematics::TrackingError error;  ///< eq. 4, robot frame
  PidGains gains;                   ///< the x channel's current K_P K_I K_D (0 if not a PID)
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Forget integrators and filters; the next step starts bumplessly. Real-time safe.
  virtual void reset() noexcept = 0;
  /// One control step. Real-time safe: no allocation, no locks, no I/O.
  [[nodiscard]] virtual ControllerOutput step(const ControllerInput& in) noexcept = 0;
  /// Not real-time safe only in the sense that callers should not log it per cycle.
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

}  // namespace ddmr::control
