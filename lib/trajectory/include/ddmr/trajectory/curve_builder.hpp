#pragma once

// Two ways to turn a list of 2-D points into a NurbsCurve. Start-up only (allocates,
// throws CurveError).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ddmr/trajectory/nurbs_curve.hpp"

namespace ddmr::trajectory {

enum class Parametrization { kChordLength, kCentripetal };

/// The points are the control polygon, with a clamped uniform knot vector: the curve
/// starts at the first point and ends at the last, and repeated points pull it closer
/// (Table I's A13 = A14). `weights` may be empty (all 1). Needs degree+1 distinct points.
[[nodiscard]] NurbsCurve curve_from_control_points(const std::vector<Eigen::Vector2d>& points,
                                                   int degree,
                                                   const std::vector<double>& weights = {});

/// Global interpolation (The NURBS Book A9.1): a non-rational curve through every point,
/// with chord-length or centripetal parameters and knots by averaging (eq. 9.8).
/// Consecutive duplicate points are removed first; each removal appends a line to
/// `warnings`. Needs degree+1 distinct points after that.
[[nodiscard]] NurbsCurve interpolate_points(const std::vector<Eigen::Vector2d>& points, int degree,
                                            Parametrization parametrization,
                                            std::vector<std::string>& warnings);

/// The number of distinct points (exact comparison), for the degree+1 check.
[[nodiscard]] std::size_t distinct_point_count(const std::vector<Eigen::Vector2d>& points);

}  // namespace ddmr::trajectory
