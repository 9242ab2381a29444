#include "ddmr/trajectory/curve_span.hpp"

#include <Eigen/Core>
#include <cstddef>

namespace ddmr::trajectory {
namespace {

/// A5.1: inserts knot `u` (already present `s` times, at most p - s more) `r` times; `k` is
/// the span index with knots[k] <= u < knots[k+1].
void insert_knot(std::vector<double>& knots, std::vector<Eigen::Vector3d>& pw, int p, double u,
                 int k, int s, int r) {
  const int np = static_cast<int>(pw.size()) - 1;
  const int mp = np + p + 1;
  std::vector<double> uq(knots.size() + static_cast<std::size_t>(r));
  for (int i = 0; i <= k; ++i) {
    uq[i] = knots[i];
  }
  for (int i = 1; i <= r; ++i) {
    uq[k + i] = u;
  }
  for (int i = k + 1; i <= mp; ++i) {
    uq[i + r] = knots[i];
  }
  std::vector<Eigen::Vector3d> qw(pw.size() + static_cast<std::size_t>(r));
  for (int i = 0; i <= k - p; ++i) {
    qw[i] = pw[i];
  }
  for (int i = k - s; i <= np; ++i) {
    qw[i + r] = pw[i];
  }
  std::vector<Eigen::Vector3d> rw(static_cast<std::size_t>(p - s) + 1);
  for (int i = 0; i <= p - s; ++i) {
    rw[i] = pw[k - p + i];
  }
  int l = 0;
  for (int j = 1; j <= r; ++j) {
    l = k - p + j;
    for (int i = 0; i <= p - j - s; ++i) {
      const double alpha = (u - knots[l + i]) / (knots[i + k + 1] - knots[l + i]);
      rw[i] = alpha * rw[i + 1] + (1.0 - alpha) * rw[i];
    }
    qw[l] = rw[0];
    qw[k + r - j - s] = rw[p - j - s];
  }
  for (int i = l + 1; i < k - s; ++i) {
    qw[i] = rw[i - l];
  }
  knots = std::move(uq);
  pw = std::move(qw);
}

}  // namespace

std::vector<CurveSpan> curve_spans(const NurbsCurve& curve) {
  const int p = curve.degree();
  std::vector<double> knots = curve.knots();
  std::vector<Eigen::Vector3d> pw;
  pw.reserve(curve.control_points().size());
  for (std::size_t i = 0; i < curve.control_points().size(); ++i) {
    const double w = curve.weights()[i];
    pw.emplace_back(w * curve.control_points()[i].x(), w * curve.control_points()[i].y(), w);
  }
  const double lo = curve.u_min();
  const double hi = curve.u_max();
  // Raise every distinct knot value in [lo, hi] to multiplicity p, left to right.
  for (std::size_t i = 0; i < knots.size();) {
    std::size_t j = i;
    while (j < knots.size() && knots[j] == knots[i]) {
      ++j;
    }
    const double v = knots[i];
    const int s = static_cast<int>(j - i);
    if (v >= lo && v <= hi && s < p) {
      insert_knot(knots, pw, p, v, static_cast<int>(j) - 1, s, p - s);
      j += static_cast<std::size_t>(p - s);
    }
    i = j;
  }
  std::vector<CurveSpan> spans;
  const int n = static_cast<int>(pw.size()) - 1;
  for (int k = p; k <= n; ++k) {
    if (!(knots[k] < knots[k + 1]) || knots[k] < lo || knots[k + 1] > hi) {
      continue;
    }
    std::vector<double> x(p + 1);
    std::vector<double> y(p + 1);
    std::vector<double> w(p + 1);
    for (int i = 0; i <= p; ++i) {
      x[i] = pw[k - p + i].x();
      y[i] = pw[k - p + i].y();
      w[i] = pw[k - p + i].z();
    }
    CurveSpan span;
    span.u0 = knots[k];
    span.u1 = knots[k + 1];
    span.wx = BernsteinPolynomial(std::move(x));
    span.wy = BernsteinPolynomial(std::move(y));
    span.w = BernsteinPolynomial(std::move(w));
    const BernsteinPolynomial dw = span.w.derivative();
    span.nx = span.w * span.wx.derivative() - dw * span.wx;
    span.ny = span.w * span.wy.derivative() - dw * span.wy;
    spans.push_back(std::move(span));
  }
  return spans;
}

}  // namespace ddmr::trajectory
