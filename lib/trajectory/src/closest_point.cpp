#include "ddmr/trajectory/closest_point.hpp"

#include <algorithm>
#include <cmath>

namespace ddmr::trajectory {
namespace {

/// f(u) = C'.(C - p) is zero at a closest point, negative before it and positive after.
double slope(const NurbsCurve& curve, const Eigen::Vector2d& p, double u) noexcept {
  const CurveDerivatives d = curve.derivatives(u, 1);
  return d[1].dot(d[0] - p);
}

/// Newton on f with f' = C''.(C - p) + |C'|^2, safeguarded by bisection on [lo, hi]
/// whenever f changes sign there (a sharp turn can make f' <= 0 near the minimum).
double refine(const NurbsCurve& curve, const Eigen::Vector2d& p, double u, double lo,
              double hi) noexcept {
  const bool bracketed = slope(curve, p, lo) < 0.0 && slope(curve, p, hi) > 0.0;
  for (int iter = 0; iter < 60; ++iter) {
    const CurveDerivatives d = curve.derivatives(u, 2);
    const Eigen::Vector2d r = d[0] - p;
    const double f = d[1].dot(r);
    const double df = d[2].dot(r) + d[1].squaredNorm();
    if (bracketed) {
      (f < 0.0 ? lo : hi) = u;
    }
    double next = df > 0.0 ? u - f / df : (bracketed ? 0.5 * (lo + hi) : u);
    if (!(next >= lo && next <= hi)) {
      next = bracketed ? 0.5 * (lo + hi) : std::clamp(next, lo, hi);
    }
    const bool done =
        std::abs(next - u) <= 1e-15 * std::max(1.0, std::abs(u)) || (bracketed && hi - lo <= 1e-15);
    u = next;
    if (done || (!bracketed && !(df > 0.0))) {
      break;
    }
  }
  return u;
}

}  // namespace

Projection closest_point(const NurbsCurve& curve, const Eigen::Vector2d& p, double u_lo,
                         double u_hi, int samples, double u_hint) noexcept {
  u_lo = std::clamp(u_lo, curve.u_min(), curve.u_max());
  u_hi = std::clamp(u_hi, curve.u_min(), curve.u_max());
  if (u_hi < u_lo) {
    std::swap(u_lo, u_hi);
  }
  samples = std::max(samples, 3);
  const double step = (u_hi - u_lo) / (samples - 1);
  auto dist2 = [&](double u) { return (curve.point(u) - p).squaredNorm(); };

  double best_u = u_lo;
  double best_d2 = dist2(u_lo);
  auto consider = [&](double u) {
    const double refined = refine(curve, p, u, std::max(u_lo, u - step), std::min(u_hi, u + step));
    for (double candidate : {u, refined}) {
      const double d2 = dist2(candidate);
      if (d2 < best_d2) {
        best_d2 = d2;
        best_u = candidate;
      }
    }
  };
  // Refine around every local minimum of the sampled distance: a curve that loops back
  // near itself has several, and the nearest sample need not lie on the nearest branch.
  double prev = best_d2;
  double here = dist2(u_lo + step);
  for (int i = 1; i < samples; ++i) {
    const double u = u_lo + step * i;
    const double next = i + 1 < samples ? dist2(u + step) : INFINITY;
    if (here <= prev && here <= next) {
      consider(u);
    }
    prev = here;
    here = next;
  }
  consider(u_lo);
  if (u_hint >= u_lo && u_hint <= u_hi) {
    consider(u_hint);
  }
  Projection out;
  out.u = best_u;
  out.point = curve.point(best_u);
  out.distance_m = std::sqrt(best_d2);
  return out;
}

Projection closest_point(const NurbsCurve& curve, const Eigen::Vector2d& p) noexcept {
  const int spans = static_cast<int>(curve.control_points().size()) - curve.degree();
  return closest_point(curve, p, curve.u_min(), curve.u_max(), 16 * spans + 2);
}

}  // namespace ddmr::trajectory
