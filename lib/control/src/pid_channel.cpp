#include "ddmr/control/pid_channel.hpp"

#include <algorithm>
#include <cmath>

namespace ddmr::control {

void PidChannel::reset() noexcept {
  integral_ = 0.0;
  derivative_ = 0.0;
  previous_error_ = 0.0;
  previous_output_ = 0.0;
  started_ = false;
  saturated_ = false;
}

double PidChannel::step(double error, const PidGains& gains, double dt_s) noexcept {
  if (!std::isfinite(error)) {
    return previous_output_;
  }
  if (!started_) {
    previous_error_ = error;  // bumpless: the first derivative is zero
    derivative_ = 0.0;
    started_ = true;
  } else if (dt_s > 0.0) {
    const double raw = (error - previous_error_) / dt_s;
    const double tau = limits_.derivative_filter_tau_s;
    derivative_ += (tau > 0.0 ? dt_s / (tau + dt_s) : 1.0) * (raw - derivative_);
    previous_error_ = error;
  } else {
    return previous_output_;
  }
  const double unsaturated = gains.kp * error + integral_ + gains.kd * derivative_;
  const double output = std::clamp(unsaturated, -limits_.output_limit, limits_.output_limit);
  saturated_ = output != unsaturated;
  if (dt_s > 0.0) {
    integral_ += gains.ki * error * dt_s;
    if (saturated_ && limits_.anti_windup_time_s > 0.0) {
      integral_ += (output - unsaturated) * dt_s / limits_.anti_windup_time_s;
    }
    integral_ = std::clamp(integral_, -limits_.integral_limit, limits_.integral_limit);
  }
  previous_output_ = output;
  return output;
}

}  // namespace ddmr::control
