#include "ddmr/trajectory/limited_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "curve_pose.hpp"
#include "ddmr/trajectory/arc_length.hpp"
#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {
namespace {

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw CurveError(std::string("speed limit ") + name + " must be positive and finite");
  }
}

}  // namespace

ReferenceTable make_limited_profile(const NurbsCurve& curve, const SpeedLimits& limits,
                                    double period_s) {
  require_positive(limits.v_max_m_s, "v_max");
  require_positive(limits.a_max_m_s2, "a_max");
  require_positive(limits.a_lat_max_m_s2, "a_lat_max");
  require_positive(limits.omega_max_rad_s, "omega_max");
  require_positive(limits.wheel_speed_max_rad_s, "wheel_speed_max");
  require_positive(limits.wheel_radius_m, "wheel_radius");
  require_positive(limits.half_track_m, "half_track");
  require_positive(limits.ds_m, "ds");
  require_positive(period_s, "period");

  const ArcLength arc(curve);
  const double length = arc.total_m();
  const auto n = static_cast<std::size_t>(std::max(2.0, std::ceil(length / limits.ds_m)));
  const double ds = length / static_cast<double>(n);

  // Curvature caps at every grid point.
  std::vector<double> u(n + 1);
  std::vector<double> v(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    u[i] = arc.parameter_at(ds * static_cast<double>(i));
    const double kappa = std::abs(curve.curvature(u[i]));
    double cap = limits.v_max_m_s;
    if (kappa > 0.0) {
      cap = std::min(cap, std::sqrt(limits.a_lat_max_m_s2 / kappa));
      cap = std::min(cap, limits.omega_max_rad_s / kappa);
    }
    cap = std::min(cap, limits.wheel_speed_max_rad_s * limits.wheel_radius_m /
                            (1.0 + kappa * limits.half_track_m));
    v[i] = cap;
  }
  v.front() = 0.0;
  v.back() = 0.0;
  // v^2 = v0^2 + 2 a ds: acceleration forward, braking backward.
  for (std::size_t i = 1; i <= n; ++i) {
    v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * limits.a_max_m_s2 * ds));
  }
  for (std::size_t i = n; i-- > 0;) {
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * limits.a_max_m_s2 * ds));
  }
  // Time at every grid point; constant acceleration between points.
  std::vector<double> t(n + 1, 0.0);
  for (std::size_t i = 1; i <= n; ++i) {
    const double v_sum = v[i - 1] + v[i];
    t[i] = t[i - 1] + (v_sum > 0.0 ? 2.0 * ds / v_sum : 0.0);
  }

  // Resample on the uniform time grid.
  const double duration = t.back();
  const auto steps = static_cast<std::size_t>(std::ceil(duration / period_s - 1e-9));
  std::vector<ReferenceSample> table;
  table.reserve(steps + 1);
  std::size_t seg = 0;
  for (std::size_t k = 0; k <= steps; ++k) {
    const double time = std::min(static_cast<double>(k) * period_s, duration);
    while (seg + 1 < n && t[seg + 1] < time) {
      ++seg;
    }
    const double dt = t[seg + 1] - t[seg];
    const double tau = std::clamp(dt > 0.0 ? (time - t[seg]) / dt : 0.0, 0.0, 1.0);
    // Constant acceleration a on the segment: v(tau) linear, s quadratic in time.
    const double speed = v[seg] + tau * (v[seg + 1] - v[seg]);
    const double s_along = ds * static_cast<double>(seg) + 0.5 * (v[seg] + speed) * tau * dt;
    const double uk = k == steps ? curve.u_max() : arc.parameter_at(s_along);
    ReferenceSample s;
    s.t_s = static_cast<double>(k) * period_s;
    const CurveDerivatives d = fill_curve_pose(curve, uk, k == 0, k == 0 ? s : table.back(), s);
    s.v_m_s = k == steps ? 0.0 : speed;
    const double param_speed = d[1].norm();
    // omega = v kappa = heading_rate * du/dt, the form that stays finite where C' vanishes.
    s.omega_rad_s = param_speed > curve.vanishing_speed()
                        ? curve.heading_rate(uk) * s.v_m_s / param_speed
                        : 0.0;
    s.s_m = k == steps ? length : s_along;
    table.push_back(s);
  }
  return ReferenceTable(std::move(table), period_s);
}

}  // namespace ddmr::trajectory
