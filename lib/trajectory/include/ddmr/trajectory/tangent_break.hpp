#pragma once

// Tangent breaks: interior points of a curve where the direction of travel jumps (a knot
// where the curve is only C0, every corner of a degree-1 polygon) or where C' vanishes
// (repeated control points, a cusp). A robot cannot take them while moving: the limited
// profile stops at each and turns in place, the paper profile refuses the curve. Found
// exactly from the spans' polynomials, not by sampling. Start-up only: allocates.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ddmr/trajectory/curve_span.hpp"
#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

/// A smaller jump of the heading at a knot where C' does not vanish is not a break.
inline constexpr double kTangentBreakMinTurnRad = 1e-9;

struct TangentBreak {
  double u = 0.0;
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();
  double heading_in_rad = 0.0;   ///< direction of travel arriving (limit from below)
  double heading_out_rad = 0.0;  ///< direction of travel leaving (limit from above)
  /// heading_out - heading_in, left positive, in [-pi, pi]; a cusp (a reversal) turns by
  /// pi in the sense the curve bends there.
  double turn_rad = 0.0;
  bool stalls_in = false;   ///< C' vanishes approaching the point (kappa may be unbounded)
  bool stalls_out = false;  ///< C' vanishes leaving it
};

/// The breaks in order of u (the domain's ends are not breaks).
[[nodiscard]] std::vector<TangentBreak> find_tangent_breaks(const std::vector<CurveSpan>& spans);
[[nodiscard]] std::vector<TangentBreak> find_tangent_breaks(const NurbsCurve& curve);

/// "(1.000, 0.000) m, u = 0.25, turn 90.0 deg left" (and "C' vanishes" where it does), for
/// warnings and errors.
[[nodiscard]] std::string describe(const TangentBreak& b);

/// Whether C' vanishes at the start (end) of the domain, by the same test as the breaks.
[[nodiscard]] bool stalls_at_start(const std::vector<CurveSpan>& spans);
[[nodiscard]] bool stalls_at_end(const std::vector<CurveSpan>& spans);

}  // namespace ddmr::trajectory
