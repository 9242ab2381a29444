#include "ddmr/trajectory/arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ddmr::trajectory {
namespace {

// 10-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30).
constexpr double kNodes[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                              0.8650633666889845, 0.9739065285171717};
constexpr double kWeights[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                0.1494513491505806, 0.0666713443086881};

}  // namespace

ArcLength::ArcLength(NurbsCurve curve, int pieces_per_span) : curve_(std::move(curve)) {
  pieces_per_span = std::max(pieces_per_span, 1);
  const auto& knots = curve_.knots();
  const int p = curve_.degree();
  const int n = static_cast<int>(curve_.control_points().size()) - 1;
  u_breaks_.push_back(knots[p]);
  s_breaks_.push_back(0.0);
  for (int i = p; i <= n; ++i) {
    const double a = knots[i];
    const double b = knots[i + 1];
    if (b <= a) {
      continue;
    }
    for (int k = 1; k <= pieces_per_span; ++k) {
      const double u0 = u_breaks_.back();
      const double u1 = k == pieces_per_span ? b : a + (b - a) * k / pieces_per_span;
      s_breaks_.push_back(s_breaks_.back() + integrate(u0, u1));
      u_breaks_.push_back(u1);
    }
  }
}

double ArcLength::integrate(double a, double b) const noexcept {
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) {
    sum += kWeights[i] * (curve_.derivatives(mid - half * kNodes[i], 1)[1].norm() +
                          curve_.derivatives(mid + half * kNodes[i], 1)[1].norm());
  }
  return sum * half;
}

double ArcLength::length_at(double u) const noexcept {
  if (std::isnan(u)) {
    return 0.0;
  }
  u = std::clamp(u, u_breaks_.front(), u_breaks_.back());
  const auto it = std::upper_bound(u_breaks_.begin(), u_breaks_.end(), u);
  if (it == u_breaks_.end()) {
    return s_breaks_.back();
  }
  const std::size_t piece = static_cast<std::size_t>(it - u_breaks_.begin()) - 1;
  return s_breaks_[piece] + integrate(u_breaks_[piece], u);
}

double ArcLength::parameter_at(double s) const noexcept {
  if (std::isnan(s) || s <= 0.0) {
    return u_breaks_.front();
  }
  if (s >= s_breaks_.back()) {
    return u_breaks_.back();
  }
  const auto it = std::upper_bound(s_breaks_.begin(), s_breaks_.end(), s);
  const std::size_t piece = static_cast<std::size_t>(it - s_breaks_.begin()) - 1;
  double lo = u_breaks_[piece];
  double hi = u_breaks_[piece + 1];
  const double s_lo = s_breaks_[piece];
  const double s_hi = s_breaks_[piece + 1];
  double u = s_hi > s_lo ? lo + (hi - lo) * (s - s_lo) / (s_hi - s_lo) : lo;
  const double tolerance = 1e-13 * std::max(1.0, total_m());
  for (int iter = 0; iter < 60; ++iter) {
    const double f = s_breaks_[piece] + integrate(u_breaks_[piece], u) - s;
    if (std::abs(f) <= tolerance) {
      break;
    }
    if (f > 0.0) {
      hi = u;
    } else {
      lo = u;
    }
    const double speed = curve_.derivatives(u, 1)[1].norm();
    double next = speed > curve_.vanishing_speed() ? u - f / speed : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    }
    u = next;
  }
  return u;
}

}  // namespace ddmr::trajectory
