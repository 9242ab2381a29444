#include "ddmr/calibration/procedure_driver.hpp"

#include <algorithm>
#include <cstdlib>

#include "ddmr/kinematics/angle.hpp"
#include "ddmr/kinematics/diff_drive.hpp"

namespace ddmr::calibration {

void ProcedureDriver::Accumulator::add(double t_s, double yaw_rad) noexcept {
  if (n == 0) {
    t0 = t_s;
    yaw0 = yaw_rad;
  }
  ++n;
  sum_t += t_s - t0;
  sum_yaw += yaw_rad - yaw0;
  sum_yaw2 += (yaw_rad - yaw0) * (yaw_rad - yaw0);
}

YawWindow ProcedureDriver::Accumulator::window() const noexcept {
  YawWindow w;
  w.samples = n;
  if (n > 0) {
    w.t_mean_s = t0 + sum_t / n;
    w.yaw_mean_rad = yaw0 + sum_yaw / n;
  }
  if (n > 1) {
    w.yaw_variance_rad2 = std::max(0.0, (sum_yaw2 - sum_yaw * sum_yaw / n) / (n - 1));
  }
  return w;
}

ProcedureDriver::ProcedureDriver(const ProcedureConfig& config,
                                 const kinematics::RobotDescription& robot)
    : config_(config),
      geometry_(robot.control_geometry()),
      wheel_speed_max_rad_s_(robot.wheel_speed_max_rad_s),
      plan_(make_plan(config)),
      duration_s_(plan_duration_s(plan_)) {
  record_.encoder_counts_per_rev = robot.encoder_counts_per_rev;
  for (const Segment& s : plan_) {
    if (s.kind == Segment::Kind::kRest) {
      record_.rests.emplace_back();
    } else {
      record_.motions.push_back(s.kind);
    }
  }
}

void ProcedureDriver::close_rest() noexcept {
  RestRecord& r = record_.rests[static_cast<std::size_t>(rest_)];
  r.first = first_.window();
  r.second = second_.window();
  r.left_counts = last_left_;
  r.right_counts = last_right_;
  r.count_spread = rest_spread_;
  first_ = {};
  second_ = {};
  rest_counts_set_ = false;
  rest_spread_ = 0;
  ++rest_;
}

ProcedureDriver::Output ProcedureDriver::step(const estimation::EstimatorInput& reading) noexcept {
  Output out;
  if (finished_) {
    out.finished = true;
    return out;
  }
  if (!started_) {
    started_ = true;
    t_start_s_ = reading.t_s;
  }
  const double t = reading.t_s - t_start_s_;
  if (reading.imu_valid) {
    // Unwrapped: the spins turn several times round, and the stops' means must not jump.
    yaw_unwrapped_rad_ =
        have_yaw_ ? yaw_unwrapped_rad_ + kinematics::wrap_angle(reading.imu_yaw_rad - last_yaw_rad_)
                  : reading.imu_yaw_rad;
    have_yaw_ = true;
    last_yaw_rad_ = reading.imu_yaw_rad;
  }

  while (segment_ < plan_.size() && t >= plan_[segment_].start_s + plan_[segment_].duration_s) {
    if (plan_[segment_].kind == Segment::Kind::kRest) {
      out.rest_closed = rest_;
      close_rest();
    }
    ++segment_;
    if (segment_ < plan_.size() && plan_[segment_].kind == Segment::Kind::kStraight) {
      // Hold the heading of the stop before (its mean: the IMU's noise averaged out).
      const YawWindow& before = record_.rests[static_cast<std::size_t>(rest_ - 1)].second;
      heading_target_rad_ = before.samples > 0 ? before.yaw_mean_rad : yaw_unwrapped_rad_;
    }
  }
  if (segment_ >= plan_.size()) {
    finished_ = true;
    out.finished = true;
    return out;
  }

  const Segment& s = plan_[segment_];
  const double tau = t - s.start_s;
  kinematics::Twist twist;
  switch (s.kind) {
    case Segment::Kind::kRest:
      if (tau >= config_.settle_s) {
        if (!rest_counts_set_) {
          rest_counts_set_ = true;
          rest_left0_ = reading.left_counts;
          rest_right0_ = reading.right_counts;
        }
        rest_spread_ = std::max({rest_spread_, std::abs(reading.left_counts - rest_left0_),
                                 std::abs(reading.right_counts - rest_right0_)});
        if (reading.imu_valid) {
          const double half = config_.settle_s + 0.5 * (s.duration_s - config_.settle_s);
          (tau < half ? first_ : second_).add(t, yaw_unwrapped_rad_);
        }
      }
      break;
    case Segment::Kind::kStraight:
      twist.v_m_s = s.speed_at(tau);
      if (have_yaw_) {
        twist.omega_rad_s = -config_.heading_gain_1_s * (yaw_unwrapped_rad_ - heading_target_rad_);
      }
      break;
    case Segment::Kind::kSpin:
      twist.omega_rad_s = s.speed_at(tau);
      break;
  }
  last_left_ = reading.left_counts;
  last_right_ = reading.right_counts;
  out.command = kinematics::inverse_kinematics(geometry_, twist);
  (void)kinematics::saturate_wheel_speeds(out.command, wheel_speed_max_rad_s_);
  return out;
}

}  // namespace ddmr::calibration
