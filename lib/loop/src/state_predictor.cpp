#include "ddmr/loop/state_predictor.hpp"

#include <algorithm>
#include <cmath>

#include "ddmr/kinematics/unicycle.hpp"

namespace ddmr::loop {

void StatePredictor::record(double t_s, const kinematics::WheelSpeeds& command) noexcept {
  history_[head_] = {t_s, command};
  head_ = (head_ + 1) % kHistory;
  wrapped_ = wrapped_ || size_ == kHistory;
  size_ = std::min(size_ + 1, kHistory);
}

kinematics::Pose2 StatePredictor::predict(double t_s, const kinematics::Pose2& pose,
                                          const kinematics::WheelSpeeds& measured) const noexcept {
  const double horizon = config_.horizon_s();
  if (!(horizon > 0.0)) {
    return pose;
  }
  const double tau = config_.motor_time_constant_s;
  const double end_s = t_s + horizon;
  kinematics::Pose2 p = pose;
  kinematics::WheelSpeeds w = measured;
  // Before the oldest command kept: that command when older ones were overwritten, else
  // (since reset) the wheels' own speed.
  kinematics::WheelSpeeds input = size_ > 0 && wrapped_ ? at(0).command : measured;
  std::size_t next = 0;  // the first command not yet acting
  while (next < size_ && at(next).t_s + config_.latency_s <= t_s) {
    input = at(next).command;
    ++next;
  }
  double now_s = t_s;
  int substeps = 0;
  while (now_s < end_s && substeps < kMaxSubsteps) {
    // The input is constant until the next command acts; substeps of at most kSubstep_s.
    const double switch_s = next < size_ ? at(next).t_s + config_.latency_s : end_s;
    const double until_s = std::min({switch_s, end_s, now_s + kSubstep_s});
    const double h = until_s - now_s;
    if (h > 0.0) {
      // Exact first-order response over h: the end speed and the mean speed.
      const double decay = tau > 0.0 ? std::exp(-h / tau) : 0.0;
      const double mean_share = tau > 0.0 ? tau / h * (1.0 - decay) : 0.0;
      const kinematics::WheelSpeeds mean{
          input.left_rad_s + (w.left_rad_s - input.left_rad_s) * mean_share,
          input.right_rad_s + (w.right_rad_s - input.right_rad_s) * mean_share};
      w.left_rad_s = input.left_rad_s + (w.left_rad_s - input.left_rad_s) * decay;
      w.right_rad_s = input.right_rad_s + (w.right_rad_s - input.right_rad_s) * decay;
      p = kinematics::integrate_arc(p, kinematics::forward_kinematics(geometry_, mean), h);
      ++substeps;
    }
    now_s = until_s;
    if (next < size_ && now_s >= switch_s) {
      input = at(next).command;
      ++next;
    }
  }
  return p;
}

}  // namespace ddmr::loop
