#include "ddmr/trajectory/paper_profile.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "curve_pose.hpp"
#include "ddmr/trajectory/arc_length.hpp"
#include "ddmr/trajectory/curve_error.hpp"

namespace ddmr::trajectory {

double max_parametric_speed(const NurbsCurve& curve) {
  const int spans = static_cast<int>(curve.control_points().size()) - curve.degree();
  const int samples = 200 * spans + 1;
  const double u0 = curve.u_min();
  const double du = (curve.u_max() - u0) / (samples - 1);
  auto speed = [&](double u) { return curve.derivatives(u, 1)[1].norm(); };
  int best = 0;
  double best_speed = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double s = speed(u0 + du * i);
    if (s > best_speed) {
      best_speed = s;
      best = i;
    }
  }
  // Golden-section refinement on the bracket around the best sample.
  double a = u0 + du * std::max(best - 1, 0);
  double b = u0 + du * std::min(best + 1, samples - 1);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a);
  double d = a + g * (b - a);
  for (int i = 0; i < 80; ++i) {
    if (speed(c) > speed(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  return std::max(best_speed, speed(0.5 * (a + b)));
}

ReferenceTable make_paper_profile(const NurbsCurve& curve, double v_max_m_s, double period_s) {
  if (!(v_max_m_s > 0.0) || !std::isfinite(v_max_m_s)) {
    throw CurveError("v_max must be positive and finite");
  }
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw CurveError("the tabulation period must be positive and finite");
  }
  const double u_span = curve.u_max() - curve.u_min();
  const double duration_s = max_parametric_speed(curve) * u_span / v_max_m_s;
  const double du_dt = u_span / duration_s;
  const ArcLength arc(curve);
  const auto steps = static_cast<std::size_t>(std::ceil(duration_s / period_s - 1e-9));
  std::vector<ReferenceSample> table;
  table.reserve(steps + 1);
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = std::min(static_cast<double>(k) * period_s, duration_s);
    const double u = curve.u_min() + du_dt * t;
    ReferenceSample s;
    s.t_s = static_cast<double>(k) * period_s;
    const CurveDerivatives d = fill_curve_pose(curve, u, k == 0, k == 0 ? s : table.back(), s);
    s.v_m_s = d[1].norm() * du_dt;
    s.omega_rad_s = curve.heading_rate(u) * du_dt;
    s.s_m = arc.length_at(u);
    table.push_back(s);
  }
  return ReferenceTable(std::move(table), period_s);
}

}  // namespace ddmr::trajectory
