#include "ddmr/trajectory/curve_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ddmr::trajectory {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Bisection stops when the hull bound of kappa^2 is within this of its sampled maximum.
constexpr double kCurvatureSlack = 1e-3;
/// ... or below this kappa^2 (1e-6 1/m), where no limit can depend on it.
constexpr double kCurvatureFloorSq = 1e-12;
constexpr int kCurvatureDepth = 40;
constexpr double kSpeedSlack = 1e-10;
constexpr int kSpeedDepth = 60;

/// max_i p_i / q_i when every q_i > 0, else +inf.
double hull_ratio(const BernsteinPolynomial& p, const BernsteinPolynomial& q) noexcept {
  const auto& pc = p.coefficients();
  const auto& qc = q.coefficients();
  double best = 0.0;
  for (std::size_t i = 0; i < qc.size(); ++i) {
    if (!(qc[i] > 0.0)) {
      return kInfinity;
    }
    best = std::max(best, pc[i] / qc[i]);
  }
  return best;
}

/// The larger of the exact end values p(0)/q(0) and p(1)/q(1) (0 where q vanishes).
double end_ratio(const BernsteinPolynomial& p, const BernsteinPolynomial& q) noexcept {
  const auto& pc = p.coefficients();
  const auto& qc = q.coefficients();
  const double a = qc.front() > 0.0 ? pc.front() / qc.front() : 0.0;
  const double b = qc.back() > 0.0 ? pc.back() / qc.back() : 0.0;
  return std::max({a, b, 0.0});
}

double curvature_sq_bound(const BernsteinPolynomial& p, const BernsteinPolynomial& q, int depth) {
  const double hull = hull_ratio(p, q);
  if (hull <= end_ratio(p, q) * (1.0 + kCurvatureSlack) + kCurvatureFloorSq) {
    return hull;
  }
  if (depth == 0) {
    return hull;
  }
  auto [pl, pr] = p.split(0.5);
  auto [ql, qr] = q.split(0.5);
  const double left = curvature_sq_bound(pl, ql, depth - 1);
  if (left == kInfinity) {
    return kInfinity;
  }
  return std::max(left, curvature_sq_bound(pr, qr, depth - 1));
}

/// Branch and bound for max p/q (q > 0 throughout): `best` is the largest value seen so far
/// (a lower bound of the maximum); returns an upper bound of p/q on this piece.
double speed_sq_bound(const BernsteinPolynomial& p, const BernsteinPolynomial& q, int depth,
                      double& best) {
  best = std::max(best, end_ratio(p, q));
  const double hull = hull_ratio(p, q);
  if (hull <= best * (1.0 + kSpeedSlack) || depth == 0) {
    return hull;
  }
  auto [pl, pr] = p.split(0.5);
  auto [ql, qr] = q.split(0.5);
  const double left = speed_sq_bound(pl, ql, depth - 1, best);
  return std::max(left, speed_sq_bound(pr, qr, depth - 1, best));
}

}  // namespace

CurveBounds::CurveBounds(const NurbsCurve& curve) : spans_(curve_spans(curve)) {
  squares_.reserve(spans_.size());
  for (const CurveSpan& s : spans_) {
    const BernsteinPolynomial dnx = s.nx.derivative();
    const BernsteinPolynomial dny = s.ny.derivative();
    const BernsteinPolynomial cross = s.nx * dny - s.ny * dnx;
    const BernsteinPolynomial n2 = s.nx * s.nx + s.ny * s.ny;
    const BernsteinPolynomial w2 = s.w * s.w;
    const BernsteinPolynomial w4 = w2 * w2;
    SpanSquares sq;
    sq.kappa_num = w4 * (cross * cross);
    sq.kappa_den = n2 * n2 * n2;
    sq.speed_den = w4;
    sq.speed_num = n2.elevated(w4.degree());
    squares_.push_back(std::move(sq));
  }
}

std::size_t CurveBounds::span_index(double u0, double u1) const noexcept {
  const double mid = 0.5 * (u0 + u1);
  const auto it = std::upper_bound(spans_.begin(), spans_.end(), mid,
                                   [](double u, const CurveSpan& s) { return u < s.u1; });
  return it == spans_.end() ? spans_.size() - 1 : static_cast<std::size_t>(it - spans_.begin());
}

double CurveBounds::max_abs_curvature(double u0, double u1) const {
  if (u1 < u0) {
    std::swap(u0, u1);
  }
  const std::size_t i = span_index(u0, u1);
  const CurveSpan& s = spans_[i];
  const double t0 = std::clamp(s.t_of(u0), 0.0, 1.0);
  const double t1 = std::clamp(s.t_of(u1), 0.0, 1.0);
  const BernsteinPolynomial p = squares_[i].kappa_num.restricted(t0, t1);
  const BernsteinPolynomial q = squares_[i].kappa_den.restricted(t0, t1);
  return std::sqrt(curvature_sq_bound(p, q, kCurvatureDepth));
}

double CurveBounds::max_parametric_speed() const {
  // A first lower bound from samples makes the branch and bound prune early.
  double best = 0.0;
  std::vector<double> scale(spans_.size());
  for (std::size_t i = 0; i < spans_.size(); ++i) {
    const double du = spans_[i].u1 - spans_[i].u0;
    scale[i] = 1.0 / (du * du);
    for (int k = 0; k <= 16; ++k) {
      const double t = k / 16.0;
      best = std::max(best, squares_[i].speed_num(t) / squares_[i].speed_den(t) * scale[i]);
    }
  }
  double bound = 0.0;
  for (std::size_t i = 0; i < spans_.size(); ++i) {
    // Work in this span's units (|dC/dt|^2) so that `best` compares like with like.
    double span_best = best / scale[i];
    const double b =
        speed_sq_bound(squares_[i].speed_num, squares_[i].speed_den, kSpeedDepth, span_best);
    best = std::max(best, span_best * scale[i]);
    bound = std::max(bound, b * scale[i]);
  }
  return std::sqrt(bound);
}

}  // namespace ddmr::trajectory
