#include "ddmr/calibration/procedure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ddmr::calibration {
namespace {

void require_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("calibration procedure: ") + name +
                                " must be a finite number > 0");
  }
}

/// A trapezoid covering `amount` at up to `peak` with `accel`: the duration, and the peak
/// actually reached (sqrt(accel amount) when the legs are too short to reach `peak`).
Segment motion(Segment::Kind kind, double sign, double amount, double peak, double accel) {
  Segment s;
  s.kind = kind;
  s.sign = sign;
  s.accel = accel;
  s.peak = std::min(peak, std::sqrt(accel * amount));
  s.duration_s = amount / s.peak + s.peak / accel;
  return s;
}

}  // namespace

double Segment::speed_at(double t_s) const noexcept {
  if (kind == Kind::kRest || !(t_s > 0.0) || !(t_s < duration_s)) {
    return 0.0;
  }
  return sign * std::min({peak, accel * t_s, accel * (duration_s - t_s)});
}

std::vector<Segment> make_plan(const ProcedureConfig& c) {
  require_positive(c.rest_s, "rest_s");
  require_positive(c.settle_s, "settle_s");
  require_positive(c.straight_m, "straight_m");
  require_positive(c.straight_speed_m_s, "straight_speed_m_s");
  require_positive(c.straight_accel_m_s2, "straight_accel_m_s2");
  require_positive(c.heading_gain_1_s, "heading_gain_1_s");
  require_positive(c.spin_turns, "spin_turns");
  require_positive(c.spin_rate_rad_s, "spin_rate_rad_s");
  require_positive(c.spin_accel_rad_s2, "spin_accel_rad_s2");
  if (c.repeats < 1) {
    throw std::invalid_argument("calibration procedure: repeats must be >= 1");
  }
  // Half of a stop is recorded after the settling, in two halves (the IMU's drift between
  // them): each half needs samples.
  if (!(c.settle_s < 0.5 * c.rest_s)) {
    throw std::invalid_argument("calibration procedure: settle_s must be below half of rest_s");
  }
  Segment rest;
  rest.duration_s = c.rest_s;
  const double turn_rad = 2.0 * std::numbers::pi * c.spin_turns;
  std::vector<Segment> plan{rest};
  for (int i = 0; i < c.repeats; ++i) {
    for (const double sign : {1.0, -1.0}) {
      plan.push_back(motion(Segment::Kind::kStraight, sign, c.straight_m, c.straight_speed_m_s,
                            c.straight_accel_m_s2));
      plan.push_back(rest);
    }
    for (const double sign : {1.0, -1.0}) {
      plan.push_back(
          motion(Segment::Kind::kSpin, sign, turn_rad, c.spin_rate_rad_s, c.spin_accel_rad_s2));
      plan.push_back(rest);
    }
  }
  double t = 0.0;
  for (Segment& s : plan) {
    s.start_s = t;
    t += s.duration_s;
  }
  return plan;
}

double plan_duration_s(const std::vector<Segment>& plan) noexcept {
  return plan.empty() ? 0.0 : plan.back().start_s + plan.back().duration_s;
}

}  // namespace ddmr::calibration
