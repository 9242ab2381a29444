#include "ddmr/trajectory/arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ddmr::trajectory {
namespace {

// Gauss-Kronrod 7/15 on [-1, 1] (QUADPACK qk15): Kronrod nodes x[0..7] (x[7] = 0), with
// the Gauss nodes at x[1], x[3], x[5], x[7].
constexpr double kX[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                          0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                          0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                          0.207784955007898467600689403773245, 0.0};
constexpr double kWk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kWg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                           0.381830050505118944950369775488975,
                           0.417959183673469387755102040816327};
constexpr int kMaxDepth = 50;

}  // namespace

ArcLength::ArcLength(NurbsCurve curve, double tolerance_per_m)
    : curve_(std::move(curve)), tolerance_per_m_(tolerance_per_m) {
  const auto& knots = curve_.knots();
  const int p = curve_.degree();
  const int n = static_cast<int>(curve_.control_points().size()) - 1;
  const double domain = curve_.u_max() - curve_.u_min();
  // A first estimate of the length sets the absolute error budget.
  double estimate = 0.0;
  for (int i = p; i <= n; ++i) {
    for (int k = 0; k < 8 && knots[i + 1] > knots[i]; ++k) {
      const double h = (knots[i + 1] - knots[i]) / 8.0;
      estimate += integrate(knots[i] + k * h, knots[i] + (k + 1) * h);
    }
  }
  const double budget_per_u = 0.1 * tolerance_per_m_ * estimate / domain;

  u_breaks_.push_back(curve_.u_min());
  s_breaks_.push_back(0.0);
  struct Piece {
    double a;
    double b;
    int depth;
  };
  std::vector<Piece> stack;
  for (int i = p; i <= n; ++i) {
    if (!(knots[i + 1] > knots[i])) {
      continue;
    }
    stack.push_back({knots[i], knots[i + 1], 0});
    while (!stack.empty()) {  // depth first, left to right
      const Piece piece = stack.back();
      stack.pop_back();
      double error = 0.0;
      const double value = integrate(piece.a, piece.b, error);
      if (error <= budget_per_u * (piece.b - piece.a) || piece.depth >= kMaxDepth) {
        s_breaks_.push_back(s_breaks_.back() + value);
        u_breaks_.push_back(piece.b);
      } else {
        const double mid = 0.5 * (piece.a + piece.b);
        stack.push_back({mid, piece.b, piece.depth + 1});
        stack.push_back({piece.a, mid, piece.depth + 1});
      }
    }
  }
  u_breaks_.back() = curve_.u_max();
}

double ArcLength::integrate(double a, double b, double& error) const noexcept {
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  auto f = [&](double u) { return curve_.derivatives(u, 1)[1].norm(); };
  const double center = f(mid);
  double kronrod = kWk[7] * center;
  double gauss = kWg[3] * center;
  for (int i = 0; i < 7; ++i) {
    const double pair = f(mid - half * kX[i]) + f(mid + half * kX[i]);
    kronrod += kWk[i] * pair;
    if (i % 2 == 1) {
      gauss += kWg[i / 2] * pair;
    }
  }
  error = std::abs((kronrod - gauss) * half);
  return kronrod * half;
}

double ArcLength::integrate(double a, double b) const noexcept {
  double error = 0.0;
  return integrate(a, b, error);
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
    const double f = s_lo + integrate(u_breaks_[piece], u) - s;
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
    if (hi - lo <= 1e-16 * std::max(1.0, std::abs(u))) {
      break;
    }
  }
  return u;
}

}  // namespace ddmr::trajectory
