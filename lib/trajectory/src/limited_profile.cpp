#include "ddmr/trajectory/limited_profile.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include "curve_pose.hpp"
#include "ddmr/trajectory/arc_length.hpp"
#include "ddmr/trajectory/curve_bounds.hpp"
#include "ddmr/trajectory/curve_error.hpp"
#include "ddmr/trajectory/tangent_break.hpp"
#include "ddmr/trajectory/turn_in_place.hpp"
#include "ddmr/trajectory/work_bounds.hpp"
#include "motion_segment.hpp"

namespace ddmr::trajectory {
namespace {

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw CurveError(std::string("speed limit ") + name + " must be positive and finite");
  }
}

/// A point where the profile is at rest: the domain's ends and every tangent break.
struct Stop {
  double u = 0.0;
  double s_m = 0.0;
  bool stalls_before = false;  ///< C' vanishes approaching it: keep the clearance
  bool stalls_after = false;
  bool is_break = false;
  double turn_rad = 0.0;
};

/// One phase of the motion: along a segment, or a turn in place at a stop.
struct Phase {
  double t0_s = 0.0;
  std::unique_ptr<MotionSegment> motion;
  std::optional<TurnInPlace> turn;
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();  ///< where the turn happens
  double heading_start_rad = 0.0;                     ///< the heading it turns from
  double s_m = 0.0;
  double u = 0.0;
  [[nodiscard]] double duration_s() const {
    return motion ? motion->duration_s() : turn->duration_s();
  }
};

/// Every limit and the period positive and finite, else CurveError naming the first that is
/// not.
void require_valid(const SpeedLimits& limits, double period_s) {
  require_positive(limits.v_max_m_s, "v_max");
  require_positive(limits.a_max_m_s2, "a_max");
  require_positive(limits.a_lat_max_m_s2, "a_lat_max");
  require_positive(limits.omega_max_rad_s, "omega_max");
  require_positive(limits.wheel_speed_max_rad_s, "wheel_speed_max");
  require_positive(limits.wheel_radius_m, "wheel_radius");
  require_positive(limits.half_track_m, "half_track");
  require_positive(limits.ds_m, "ds");
  require_positive(period_s, "period");
}

/// The limits a motion segment keeps: the speed limits, the lateral one reduced by what the
/// linear interpolation between two samples can add.
MotionLimits motion_limits_of(const SpeedLimits& limits, double period_s) {
  MotionLimits ml;
  ml.v_max_m_s = limits.v_max_m_s;
  ml.a_max_m_s2 = limits.a_max_m_s2;
  // Between two samples v and omega are interpolated linearly; their product exceeds the
  // larger end value by at most |dv| |domega| / 4 <= (a_max period)(2 omega_max) / 4.
  const double lerp_margin = 0.5 * limits.a_max_m_s2 * limits.omega_max_rad_s * period_s;
  ml.a_lat_max_m_s2 = std::max(limits.a_lat_max_m_s2 - lerp_margin, 0.5 * limits.a_lat_max_m_s2);
  ml.omega_max_rad_s = limits.omega_max_rad_s;
  ml.wheel_speed_max_rad_s = limits.wheel_speed_max_rad_s;
  ml.wheel_radius_m = limits.wheel_radius_m;
  ml.half_track_m = limits.half_track_m;
  ml.ds_m = limits.ds_m;
  return ml;
}

/// The stops in order: the domain's start, every tangent break, the domain's end.
std::vector<Stop> find_stops(const NurbsCurve& curve, const ArcLength& arc,
                             const CurveBounds& bounds) {
  std::vector<Stop> stops;
  stops.push_back({curve.u_min(), 0.0, false, stalls_at_start(bounds.spans()), false, 0.0});
  for (const TangentBreak& b : find_tangent_breaks(bounds.spans())) {
    stops.push_back({b.u, arc.length_at(b.u), b.stalls_in, b.stalls_out, true, b.turn_rad});
  }
  stops.push_back({curve.u_max(), arc.total_m(), stalls_at_end(bounds.spans()), false, false, 0.0});
  return stops;
}

/// Motion between consecutive stops; the turns between motions. A stop's turn is the sum
/// of the breaks' turns since the last motion, corrected by the (small) heading change
/// over the clearances and any stretch too short to move along. Each phase's start time
/// is set; `duration` is their sum.
std::vector<Phase> plan_phases(const NurbsCurve& curve, const ArcLength& arc,
                               const CurveBounds& bounds, const std::vector<Stop>& stops,
                               const SpeedLimits& limits, const MotionLimits& ml,
                               double& duration) {
  const double turn_rate =
      std::min(limits.omega_max_rad_s,
               limits.wheel_speed_max_rad_s * limits.wheel_radius_m / limits.half_track_m);
  const double turn_accel = limits.a_max_m_s2 / limits.half_track_m;
  std::vector<Phase> phases;
  double pending_turn = 0.0;
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t pending_stop = kNone;
  double last_heading = 0.0;
  bool moved = false;
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
    const Stop& a = stops[i];
    const Stop& b = stops[i + 1];
    if (a.is_break) {
      pending_turn += a.turn_rad;
      if (pending_stop == kNone) {
        pending_stop = i;
      }
    }
    const double s_a = a.s_m + (a.stalls_after ? kStallClearanceM : 0.0);
    const double s_b = b.s_m - (b.stalls_before ? kStallClearanceM : 0.0);
    if (!(s_b - s_a > kStallClearanceM)) {
      continue;
    }
    const double u_a = a.stalls_after ? arc.parameter_at(s_a) : a.u;
    double u_b = b.u;
    if (b.stalls_before) {
      u_b = arc.parameter_at(s_b);
    } else if (b.is_break) {
      u_b = std::nextafter(b.u, -INFINITY);  // the value from the left of the knot
    }
    const double heading_a = curve_pose(curve, u_a).heading_rad;
    if (moved && pending_stop != kNone) {
      const double turn = pending_turn + std::remainder(heading_a - last_heading - pending_turn,
                                                        2.0 * std::numbers::pi);
      if (turn != 0.0) {
        const Stop& at = stops[pending_stop];
        Phase p;
        p.turn.emplace(turn, turn_rate, turn_accel);
        p.point_m = curve.point(at.u);
        p.heading_start_rad = last_heading;
        p.s_m = at.s_m;
        p.u = at.u;
        phases.push_back(std::move(p));
      }
    }
    pending_turn = 0.0;
    pending_stop = kNone;
    Phase p;
    p.motion = std::make_unique<MotionSegment>(arc, bounds, u_a, s_a, u_b, s_b, ml);
    phases.push_back(std::move(p));
    last_heading = curve_pose(curve, u_b).heading_rad;
    moved = true;
  }
  duration = 0.0;
  for (Phase& p : phases) {
    p.t0_s = duration;
    duration += p.duration_s();
  }
  return phases;
}

/// A turn in place's sample at `tau` into it, from the heading `turn_base` (unwrapped near
/// the sample before the turn).
void fill_turn(const Phase& p, double tau, double turn_base, ReferenceSample& s) {
  s.x_m = p.point_m.x();
  s.y_m = p.point_m.y();
  s.theta_rad = turn_base + p.turn->angle_at(tau);
  s.omega_rad_s = p.turn->rate_at(tau);
  s.v_m_s = 0.0;
  s.kappa_1_m = 0.0;
  s.s_m = p.s_m;
  s.u = p.u;
}

/// The first and the last sample: the exact ends of the curve (the motion may keep a
/// clearance from them), at rest.
void pin_to_end(const NurbsCurve& curve, bool first, double length, ReferenceSample& s) {
  const double u_end = first ? curve.u_min() : curve.u_max();
  const Eigen::Vector2d end = curve.point(u_end);
  s.x_m = end.x();
  s.y_m = end.y();
  s.u = u_end;
  s.s_m = first ? 0.0 : length;
  s.v_m_s = 0.0;
  s.omega_rad_s = 0.0;
}

/// The phases resampled on the uniform time grid of `period_s`, from 0 to `duration`.
std::vector<ReferenceSample> resample(const NurbsCurve& curve, const std::vector<Phase>& phases,
                                      double duration, double length, double period_s) {
  const auto steps = phases.empty()
                         ? std::size_t{0}
                         : static_cast<std::size_t>(std::ceil(duration / period_s - 1e-9));
  std::vector<ReferenceSample> table;
  table.reserve(steps + 1);
  std::size_t phase = 0;
  std::size_t cursor = 0;
  double turn_base = 0.0;
  bool have_turn_base = false;
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = std::min(static_cast<double>(k) * period_s, duration);
    while (phase + 1 < phases.size() && phases[phase].t0_s + phases[phase].duration_s() < t) {
      ++phase;
      cursor = 0;
      have_turn_base = false;
    }
    ReferenceSample s;
    s.t_s = static_cast<double>(k) * period_s;
    const ReferenceSample& previous = k == 0 ? s : table.back();
    if (phases.empty()) {
      fill_curve_pose(curve, curve.u_min(), true, previous, s);
    } else if (const Phase& p = phases[phase]; p.motion) {
      const MotionSegment::State st = p.motion->at(t - p.t0_s, cursor);
      const CurvePose pose = fill_curve_pose(curve, st.u, k == 0, previous, s);
      s.v_m_s = st.v_m_s;
      // omega = v kappa, of the sample's own kappa: heading_rate * du/dt is the same where C'
      // is resolvable, but where it nearly vanishes (NurbsCurve's fall-backs) the two come
      // from different points, and their ratio reached 17 rad/s at v = 4e-12 m/s.
      s.omega_rad_s = s.v_m_s * pose.kappa_1_m;
      s.s_m = st.s_m;
    } else {
      if (!have_turn_base) {  // the first sample of this turn: the heading it starts from
        turn_base = unwrap_near(p.heading_start_rad, previous.theta_rad);
        have_turn_base = true;
      }
      fill_turn(p, t - p.t0_s, turn_base, s);
    }
    if (k == 0 || k == steps) {
      pin_to_end(curve, k == 0, length, s);
    }
    table.push_back(s);
  }
  return table;
}

}  // namespace

ReferenceTable make_limited_profile(const NurbsCurve& curve, const SpeedLimits& limits,
                                    double period_s) {
  require_valid(limits, period_s);
  const ArcLength arc(curve);
  require_grid_within_bounds(arc.total_m(), limits.ds_m);
  const CurveBounds bounds(curve);
  const std::vector<Stop> stops = find_stops(curve, arc, bounds);
  double duration = 0.0;
  const std::vector<Phase> phases =
      plan_phases(curve, arc, bounds, stops, limits, motion_limits_of(limits, period_s), duration);
  require_table_within_bounds(duration, period_s);
  return ReferenceTable(resample(curve, phases, duration, arc.total_m(), period_s), period_s);
}

}  // namespace ddmr::trajectory
