#include "ddmr/trajectory/reference_table.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "ddmr/kinematics/angle.hpp"

namespace ddmr::trajectory {

ReferenceTable::ReferenceTable(std::vector<ReferenceSample> samples, double period_s)
    : samples_(std::move(samples)), period_s_(period_s) {
  if (samples_.empty()) {
    throw std::invalid_argument("a reference table needs at least one sample");
  }
  if (!(period_s_ > 0.0) || !std::isfinite(period_s_)) {
    throw std::invalid_argument("the reference table period must be > 0");
  }
}

ReferenceSample ReferenceTable::sample(double t_s) const noexcept {
  if (!(t_s > 0.0)) {  // also catches NaN
    ReferenceSample s = samples_.front();
    s.theta_rad = kinematics::wrap_angle(s.theta_rad);
    return s;
  }
  if (t_s >= samples_.back().t_s) {
    ReferenceSample s = samples_.back();
    s.t_s = t_s;
    s.theta_rad = kinematics::wrap_angle(s.theta_rad);
    s.v_m_s = 0.0;
    s.omega_rad_s = 0.0;
    return s;
  }
  const double k = t_s / period_s_;
  std::size_t i = static_cast<std::size_t>(k);
  if (i + 1 >= samples_.size()) {
    i = samples_.size() - 2;
  }
  const double f = k - static_cast<double>(i);
  const ReferenceSample& a = samples_[i];
  const ReferenceSample& b = samples_[i + 1];
  auto lerp = [f](double x, double y) { return x + f * (y - x); };
  ReferenceSample s;
  s.t_s = t_s;
  s.x_m = lerp(a.x_m, b.x_m);
  s.y_m = lerp(a.y_m, b.y_m);
  s.theta_rad = kinematics::wrap_angle(lerp(a.theta_rad, b.theta_rad));
  s.v_m_s = lerp(a.v_m_s, b.v_m_s);
  s.omega_rad_s = lerp(a.omega_rad_s, b.omega_rad_s);
  s.kappa_1_m = lerp(a.kappa_1_m, b.kappa_1_m);
  s.s_m = lerp(a.s_m, b.s_m);
  s.u = lerp(a.u, b.u);
  return s;
}

}  // namespace ddmr::trajectory
