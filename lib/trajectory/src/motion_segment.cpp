#include "motion_segment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gauss_length.hpp"

namespace ddmr::trajectory {
namespace {

/// An interval is split while it turns by more than this (h K): the cap holds over the whole
/// interval, so a narrow curvature peak would otherwise slow a whole ds.
constexpr double kTurnPerInterval = 0.02;
constexpr int kMaxSplits = 40;

}  // namespace

MotionSegment::MotionSegment(const ArcLength& arc, const CurveBounds& bounds, double u_start,
                             double s_start, double u_end, double s_end, const MotionLimits& limits)
    : arc_(&arc), bounds_(&bounds), limits_(limits) {
  const std::vector<Node> base = base_nodes(u_start, s_start, u_end, s_end);
  // Refine, and bound |kappa| on every interval.
  std::vector<double> bound;
  nodes_.push_back(base.front());
  for (std::size_t i = 0; i + 1 < base.size(); ++i) {
    refine(base[i], base[i + 1], kMaxSplits, nodes_, bound);
  }
  plan_speeds(bound);
}

MotionSegment::Node MotionSegment::node_at(double s_m, double u) const {
  return {s_m, u, 0.0, 0.0, arc_->curve().derivatives(u, 1)[1].norm()};
}

std::vector<MotionSegment::Node> MotionSegment::base_nodes(double u_start, double s_start,
                                                           double u_end, double s_end) const {
  // Base nodes: about every ds, and every knot inside (so that no interval straddles a
  // knot). Between knots they are marched along u with the 5-point rule; at each knot the
  // sum must agree with the arc length table, or that stretch is placed by u(s) instead.
  const double h = (s_end - s_start) / std::max(2.0, std::ceil((s_end - s_start) / limits_.ds_m));
  std::vector<Node> base;
  base.push_back(node_at(s_start, u_start));
  const double floor = 1e-12 * std::max(1.0, arc_->total_m());
  for (const Node& stop : stops_between(u_start, u_end, s_end)) {
    const std::size_t first = base.size();
    if (!march(stop, h, floor, base)) {  // place this stretch by the arc length table
      base.resize(first);
      place_by_table(stop, h, base);
    }
    base.push_back(stop);
  }
  if (base.size() == 2) {  // at least two intervals, or the segment cannot start
    const double s = 0.5 * (s_start + s_end);
    const double u = local_parameter(base[0], base[1], s);
    base.insert(base.begin() + 1, node_at(s, u));
  }
  return base;
}

std::vector<MotionSegment::Node> MotionSegment::stops_between(double u_start, double u_end,
                                                              double s_end) const {
  const auto& knots = arc_->curve().knots();
  std::vector<Node> stops;
  for (auto k = std::upper_bound(knots.begin(), knots.end(), u_start);
       k != knots.end() && *k < u_end; ++k) {
    if (stops.empty() || *k > stops.back().u) {
      stops.push_back(node_at(arc_->length_at(*k), *k));
    }
  }
  stops.push_back(node_at(s_end, u_end));
  return stops;
}

bool MotionSegment::march(const Node& stop, double h, double floor, std::vector<Node>& base) const {
  Node at = base.back();
  while (stop.s_m - at.s_m > 1.2 * h) {
    double du = at.speed > 0.0 ? h / at.speed : 0.5 * (stop.u - at.u);
    double ds = 0.0;
    for (int tries = 0; tries < 20; ++tries) {
      du = std::min(du, 0.5 * (stop.u - at.u));
      ds = local_length(at.u, at.u + du);
      if (ds <= 1.05 * h) {
        break;
      }
      du *= 0.9 * h / ds;
    }
    if (!(ds > 0.0) || ds > 1.05 * h || at.u + du >= stop.u) {
      return false;
    }
    at = node_at(at.s_m + ds, at.u + du);
    base.push_back(at);
  }
  return !(std::abs(local_length(at.u, stop.u) - (stop.s_m - at.s_m)) >
           1e-9 * (stop.s_m - at.s_m) + floor);
}

void MotionSegment::place_by_table(const Node& stop, double h, std::vector<Node>& base) const {
  const double s0 = base.back().s_m;
  const auto n = static_cast<std::size_t>(std::ceil((stop.s_m - s0) / h));
  for (std::size_t i = 1; i < n; ++i) {
    const double s = s0 + (stop.s_m - s0) * static_cast<double>(i) / static_cast<double>(n);
    const double u = std::clamp(arc_->parameter_at(s), base.back().u, stop.u);
    if (u > base.back().u && u < stop.u) {
      base.push_back(node_at(s, u));
    }
  }
}

double MotionSegment::speed_cap(double k) const noexcept {
  double c = limits_.v_max_m_s;
  if (k > 0.0) {
    c = std::min(c, std::sqrt(limits_.a_lat_max_m_s2 / k));
    c = std::min(c, limits_.omega_max_rad_s / k);
  }
  return std::min(
      c, limits_.wheel_speed_max_rad_s * limits_.wheel_radius_m / (1.0 + k * limits_.half_track_m));
}

void MotionSegment::plan_speeds(const std::vector<double>& bound) {
  // Caps at the nodes: each is the tighter of its two intervals'.
  const std::size_t n = nodes_.size() - 1;
  std::vector<double> v(n + 1, 0.0);
  for (std::size_t j = 1; j < n; ++j) {
    v[j] = std::min(speed_cap(bound[j - 1]), speed_cap(bound[j]));
  }
  // v^2 = v0^2 + 2 a ds: acceleration forward, braking backward.
  for (std::size_t j = 1; j <= n; ++j) {
    const double ds = nodes_[j].s_m - nodes_[j - 1].s_m;
    v[j] = std::min(v[j], std::sqrt(v[j - 1] * v[j - 1] + 2.0 * limits_.a_max_m_s2 * ds));
  }
  for (std::size_t j = n; j-- > 0;) {
    const double ds = nodes_[j + 1].s_m - nodes_[j].s_m;
    v[j] = std::min(v[j], std::sqrt(v[j + 1] * v[j + 1] + 2.0 * limits_.a_max_m_s2 * ds));
  }
  for (std::size_t j = 0; j <= n; ++j) {
    nodes_[j].v_m_s = v[j];
    if (j > 0) {
      const double ds = nodes_[j].s_m - nodes_[j - 1].s_m;
      const double v_sum = v[j - 1] + v[j];
      nodes_[j].t_s = nodes_[j - 1].t_s + (v_sum > 0.0 ? 2.0 * ds / v_sum : 0.0);
    }
  }
}

double MotionSegment::local_length(double u0, double u1) const noexcept {
  return gauss5_length(arc_->curve(), u0, u1);
}

void MotionSegment::refine(const Node& a, const Node& b, int depth, std::vector<Node>& out,
                           std::vector<double>& bound_out) const {
  const double h = b.s_m - a.s_m;
  double k = bounds_->max_abs_curvature(a.u, b.u);
  // Within the interval u(s) comes from the 5-point rule (at()), so that rule must resolve
  // |C'| there: it must agree with itself on the two halves.
  const double u_half = 0.5 * (a.u + b.u);
  const bool quadrature_ok = std::abs(local_length(a.u, b.u) - local_length(a.u, u_half) -
                                      local_length(u_half, b.u)) <= 1e-10 * h + 1e-15;
  if (depth > 0 && (!(k * h <= kTurnPerInterval) || !quadrature_ok)) {
    const double s_mid = a.s_m + 0.5 * h;
    const double u_mid = local_parameter(a, b, s_mid);
    if (u_mid > a.u && u_mid < b.u) {
      const Node mid{s_mid, u_mid, 0.0, 0.0, arc_->curve().derivatives(u_mid, 1)[1].norm()};
      refine(a, mid, depth - 1, out, bound_out);
      refine(mid, b, depth - 1, out, bound_out);
      return;
    }
  }
  if (!std::isfinite(k)) {
    // Not certifiable (C' nearly vanishes inside an interval that cannot be split further):
    // the densely sampled maximum, doubled. Stops keep their clearance from true zeros, so
    // this is a last resort that the tests do not reach.
    double sampled = 0.0;
    for (int i = 0; i <= 32; ++i) {
      sampled = std::max(sampled, std::abs(arc_->curve().curvature(a.u + (b.u - a.u) * i / 32.0)));
    }
    k = 2.0 * sampled;
  }
  // The hull bound is of kappa's polynomial form, whose products cancel near a near-cusp (|C'|
  // small, |kappa| ~ 1e6 /m) and round otherwise than the pointwise kappa the samples' omega
  // is made of: it fell 1 % below it there, and omega above omega_max. So it is never below
  // that kappa at the interval's ends and midpoint (docs/control.md, "Near-cusps").
  for (const double u : {a.u, 0.5 * (a.u + b.u), b.u}) {
    k = std::max(k, std::abs(arc_->curve().curvature(u)));
  }
  out.push_back(b);
  bound_out.push_back(k);
}

double MotionSegment::local_parameter(const Node& a, const Node& b, double s) const noexcept {
  const double h = b.s_m - a.s_m;
  if (!(h > 0.0) || s <= a.s_m) {
    return a.u;
  }
  if (s >= b.s_m) {
    return b.u;
  }
  const NurbsCurve& c = arc_->curve();
  double lo = a.u;
  double hi = b.u;
  // Cubic Hermite first guess from du/ds = 1/|C'| at both nodes.
  const double du = b.u - a.u;
  const double x = (s - a.s_m) / h;
  const double m0 = a.speed > 0.0 ? h / (a.speed * du) : 1.0;
  const double m1 = b.speed > 0.0 ? h / (b.speed * du) : 1.0;
  const double hermite =
      (x * x * x - 2 * x * x + x) * m0 + (3 * x * x - 2 * x * x * x) + (x * x * x - x * x) * m1;
  double u = a.u + du * hermite;
  if (!(u > lo && u < hi)) {
    u = a.u + du * x;
  }
  const double target = s - a.s_m;
  const double tolerance = 1e-15 + 1e-13 * h;
  for (int iter = 0; iter < 40; ++iter) {
    const double f = local_length(a.u, u) - target;
    if (std::abs(f) <= tolerance) {
      break;
    }
    (f > 0.0 ? hi : lo) = u;
    const double speed = c.derivatives(u, 1)[1].norm();
    double next = speed > 0.0 ? u - f / speed : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    }
    u = next;
  }
  return u;
}

MotionSegment::State MotionSegment::at(double t, std::size_t& cursor) const noexcept {
  const std::size_t last = nodes_.size() - 1;
  if (cursor >= last) {
    cursor = last - 1;
  }
  while (cursor + 1 < last && nodes_[cursor + 1].t_s < t) {
    ++cursor;
  }
  const Node& a = nodes_[cursor];
  const Node& b = nodes_[cursor + 1];
  if (t >= b.t_s) {
    return {b.s_m, b.u, b.v_m_s};
  }
  const double h = b.s_m - a.s_m;
  const double tau = std::max(0.0, t - a.t_s);
  // Constant acceleration on the interval: v linear, s quadratic in time.
  const double accel = h > 0.0 ? (b.v_m_s * b.v_m_s - a.v_m_s * a.v_m_s) / (2.0 * h) : 0.0;
  const double v =
      std::clamp(a.v_m_s + accel * tau, std::min(a.v_m_s, b.v_m_s), std::max(a.v_m_s, b.v_m_s));
  const double s = a.s_m + std::clamp(a.v_m_s * tau + 0.5 * accel * tau * tau, 0.0, h);
  return {s, local_parameter(a, b, s), v};
}

}  // namespace ddmr::trajectory
