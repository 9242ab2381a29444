#pragma once

// The paper's desired motion (eq. 11-13): uniform in the curve parameter, as the paper's
// finite differences with a constant parameter step per second are, with the duration
// chosen so that the largest v_d equals v_max.

#include "ddmr/trajectory/nurbs_curve.hpp"
#include "ddmr/trajectory/reference_table.hpp"

namespace ddmr::trajectory {

/// u(t) = u_min + (u_max - u_min) t / T with T = max|C'| (u_max - u_min) / v_max, so that
/// v_d = |C'| du/dt peaks at v_max and never exceeds it (max|C'| is a certified upper
/// bound, CurveBounds). omega_d = heading_rate(u) du/dt = v_d kappa keeps its sign (the
/// paper's V/rho with rho = |...| loses it). Tabulated every period_s.
/// A motion uniform in u would take a tangent break (find_tangent_breaks) at speed, with a
/// jump of the heading: such a curve is refused with a CurveError that names the corner
/// (the limited profile stops and turns in place there). Throws CurveError for
/// v_max <= 0 or period_s <= 0.
[[nodiscard]] ReferenceTable make_paper_profile(const NurbsCurve& curve, double v_max_m_s,
                                                double period_s);

/// max over u of |C'(u)|, including the one-sided values at knots: a certified upper
/// bound within 1e-10 of the true maximum (CurveBounds::max_parametric_speed).
[[nodiscard]] double max_parametric_speed(const NurbsCurve& curve);

}  // namespace ddmr::trajectory
