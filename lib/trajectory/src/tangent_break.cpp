#include "ddmr/trajectory/tangent_break.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace ddmr::trajectory {
namespace {

/// |N| below this share of the span's largest N coefficient counts as zero (as
/// NurbsCurve::vanishing_speed, 1e-9 of the curve's scale).
constexpr double kVanishing = 1e-9;
/// An interior zero closer than this (in t) to a span's end belongs to the knot.
constexpr double kEndMargin = 1e-8;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

double scale_of(const CurveSpan& s) {
  double m = 0.0;
  for (double c : s.nx.coefficients()) {
    m = std::max(m, std::abs(c));
  }
  for (double c : s.ny.coefficients()) {
    m = std::max(m, std::abs(c));
  }
  return m;
}

/// The direction of travel at t on the span from the side `side` (-1 arriving, +1
/// leaving): N(t), or where N vanishes to order k, the sign-corrected k-th derivative
/// (N(t + h) ~ N^(k)(t) h^k / k!). `order` receives k; `next` the derivative after it.
Eigen::Vector2d travel_direction(const CurveSpan& s, double t, int side, int& order,
                                 Eigen::Vector2d& next) {
  const double scale = scale_of(s);
  BernsteinPolynomial dx = s.nx;
  BernsteinPolynomial dy = s.ny;
  const int degree = s.nx.degree();
  double tolerance = kVanishing * scale;
  for (int k = 0; k <= degree; ++k) {
    const Eigen::Vector2d d(dx(t), dy(t));
    if (d.norm() > tolerance) {
      order = k;
      const Eigen::Vector2d n(dx.derivative()(t), dy.derivative()(t));
      const double sign = (side < 0 && k % 2 == 1) ? -1.0 : 1.0;
      next = n;
      return sign * d;
    }
    dx = dx.derivative();
    dy = dy.derivative();
    tolerance *= std::max(degree, 1);
  }
  order = degree + 1;
  next = Eigen::Vector2d::Zero();
  return Eigen::Vector2d::Zero();
}

/// Turn from `in` to `out`; a reversal takes the sense of `bend` (positive: left).
double turn_between(const Eigen::Vector2d& in, const Eigen::Vector2d& out, double bend) {
  const double turn = std::atan2(cross(in, out), in.dot(out));
  if (std::abs(turn) >= std::numbers::pi - 1e-12) {
    return bend < 0.0 ? -std::numbers::pi : std::numbers::pi;
  }
  return turn;
}

Eigen::Vector2d point_on(const CurveSpan& s, double t) {
  const double w = s.w(t);
  return {s.wx(t) / w, s.wy(t) / w};
}

/// Zeros of N strictly inside the span, by bisection on the convex hull of N's
/// coefficients: no zero in a piece where all of them lie beyond `tolerance` along the
/// direction of N at its middle, and one (a stretch of) zero(s) where all lie within it.
struct ZeroSearch {
  const CurveSpan& span;
  double tolerance;
  std::vector<double> found;

  void record(double a, double b) {
    // The minimum of |N|^2 near the piece, by Newton on N.N' = 0 from its middle.
    const BernsteinPolynomial dx = span.nx.derivative();
    const BernsteinPolynomial dy = span.ny.derivative();
    const BernsteinPolynomial ddx = dx.derivative();
    const BernsteinPolynomial ddy = dy.derivative();
    double t = 0.5 * (a + b);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector2d n(span.nx(t), span.ny(t));
      const Eigen::Vector2d d(dx(t), dy(t));
      const Eigen::Vector2d dd(ddx(t), ddy(t));
      const double df = d.squaredNorm() + n.dot(dd);
      if (!(df > 0.0)) {
        break;
      }
      t = std::clamp(t - n.dot(d) / df, 0.0, 1.0);
    }
    // Zeros at a span's end are the knot's (or the domain end's) business; neighbouring
    // pieces find the same zero.
    if (Eigen::Vector2d(span.nx(t), span.ny(t)).norm() > tolerance ||
        !(t > kEndMargin && t < 1.0 - kEndMargin) ||
        (!found.empty() && std::abs(t - found.back()) <= std::max(1e-9, 2.0 * (b - a)))) {
      return;
    }
    found.push_back(t);
  }

  void search(const BernsteinPolynomial& nx, const BernsteinPolynomial& ny, double a, double b,
              int depth) {
    if (found.size() > 64) {
      return;  // more zeros than any polynomial of a supported degree has
    }
    double largest = 0.0;
    for (std::size_t i = 0; i < nx.coefficients().size(); ++i) {
      largest = std::max(largest, std::hypot(nx.coefficients()[i], ny.coefficients()[i]));
    }
    if (largest <= tolerance || depth == 0) {
      record(a, b);
      return;
    }
    const Eigen::Vector2d mid(nx(0.5), ny(0.5));
    if (mid.norm() > tolerance) {
      const Eigen::Vector2d e = mid.normalized();
      double lowest = INFINITY;
      for (std::size_t i = 0; i < nx.coefficients().size(); ++i) {
        lowest = std::min(lowest, nx.coefficients()[i] * e.x() + ny.coefficients()[i] * e.y());
      }
      if (lowest > tolerance) {
        return;
      }
    }
    const double tm = 0.5 * (a + b);
    auto [xl, xr] = nx.split(0.5);
    auto [yl, yr] = ny.split(0.5);
    search(xl, yl, a, tm, depth - 1);
    search(xr, yr, tm, b, depth - 1);
  }
};

/// A span whose curve is a single point (all its control points coincide): C' vanishes on
/// all of it.
bool degenerate(const CurveSpan& s, double scale_m) {
  const auto& x = s.wx.coefficients();
  const auto& y = s.wy.coefficients();
  const auto& w = s.w.coefficients();
  const Eigen::Vector2d first(x[0] / w[0], y[0] / w[0]);
  for (std::size_t i = 1; i < w.size(); ++i) {
    if ((Eigen::Vector2d(x[i] / w[i], y[i] / w[i]) - first).norm() > 1e-12 * scale_m) {
      return false;
    }
  }
  return true;
}

double curve_scale(const std::vector<CurveSpan>& spans) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY);
  Eigen::Vector2d hi = -lo;
  for (const CurveSpan& s : spans) {
    for (std::size_t i = 0; i < s.w.coefficients().size(); ++i) {
      const Eigen::Vector2d p(s.wx.coefficients()[i] / s.w.coefficients()[i],
                              s.wy.coefficients()[i] / s.w.coefficients()[i]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  return std::max((hi - lo).norm(), 1e-300);
}

bool stalls(const CurveSpan& s, double t) {
  int order = 0;
  Eigen::Vector2d next;
  (void)travel_direction(s, t, 1, order, next);
  return order > 0;
}

}  // namespace

std::vector<TangentBreak> find_tangent_breaks(const std::vector<CurveSpan>& spans) {
  std::vector<TangentBreak> out;
  const double scale = curve_scale(spans);
  std::vector<std::size_t> live;  // the spans that are not a single point
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (!degenerate(spans[i], scale)) {
      live.push_back(i);
    }
  }
  for (std::size_t n = 0; n < live.size(); ++n) {
    const CurveSpan& s = spans[live[n]];
    // Zeros of C' inside the span: cusps (odd order, a reversal) or stalls on a smooth path.
    ZeroSearch zeros{s, kVanishing * scale_of(s), {}};
    zeros.search(s.nx, s.ny, 0.0, 1.0, 34);
    for (double t : zeros.found) {
      TangentBreak b;
      b.u = s.u0 + t * (s.u1 - s.u0);
      b.point_m = point_on(s, t);
      int order = 0;
      Eigen::Vector2d next;
      const Eigen::Vector2d in = travel_direction(s, t, -1, order, next);
      const Eigen::Vector2d out_dir = travel_direction(s, t, 1, order, next);
      b.heading_in_rad = std::atan2(in.y(), in.x());
      b.heading_out_rad = std::atan2(out_dir.y(), out_dir.x());
      b.turn_rad = turn_between(in, out_dir, cross(out_dir, next));
      b.stalls_in = b.stalls_out = true;
      out.push_back(b);
    }
    if (n + 1 == live.size()) {
      break;
    }
    // The knot after span live[n], from both sides; spans that are a single point between
    // it and the next live span make it a stall.
    const CurveSpan& r = spans[live[n + 1]];
    const bool point_spans = live[n + 1] > live[n] + 1;
    int order_in = 0;
    int order_out = 0;
    Eigen::Vector2d next_in;
    Eigen::Vector2d next_out;
    const Eigen::Vector2d in = travel_direction(s, 1.0, -1, order_in, next_in);
    const Eigen::Vector2d out_dir = travel_direction(r, 0.0, 1, order_out, next_out);
    const double bend = cross(in, order_in % 2 == 1 ? -next_in : next_in);
    const double turn = turn_between(in, out_dir, bend);
    if (!point_spans && order_in == 0 && order_out == 0 &&
        std::abs(turn) <= kTangentBreakMinTurnRad) {
      continue;
    }
    TangentBreak b;
    b.u = s.u1;
    b.point_m = point_on(s, 1.0);
    b.heading_in_rad = std::atan2(in.y(), in.x());
    b.heading_out_rad = std::atan2(out_dir.y(), out_dir.x());
    b.turn_rad = turn;
    b.stalls_in = order_in > 0 || point_spans;
    b.stalls_out = order_out > 0 || point_spans;
    out.push_back(b);
  }
  return out;
}

std::vector<TangentBreak> find_tangent_breaks(const NurbsCurve& curve) {
  return find_tangent_breaks(curve_spans(curve));
}

bool stalls_at_start(const std::vector<CurveSpan>& spans) {
  return degenerate(spans.front(), curve_scale(spans)) || stalls(spans.front(), 0.0);
}

bool stalls_at_end(const std::vector<CurveSpan>& spans) {
  return degenerate(spans.back(), curve_scale(spans)) || stalls(spans.back(), 1.0);
}

std::string describe(const TangentBreak& b) {
  char text[160];
  const double deg = b.turn_rad * 180.0 / std::numbers::pi;
  const char* sense = deg > 0.0 ? " left" : (deg < 0.0 ? " right" : "");
  std::snprintf(text, sizeof text, "(%.3f, %.3f) m, u = %.6g, turn %.1f deg%s%s", b.point_m.x(),
                b.point_m.y(), b.u, std::abs(deg), sense,
                b.stalls_in || b.stalls_out ? " (C' vanishes there)" : "");
  return text;
}

}  // namespace ddmr::trajectory
