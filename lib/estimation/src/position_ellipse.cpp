#include "ddmr/estimation/position_ellipse.hpp"

#include <algorithm>
#include <cmath>

namespace ddmr::estimation {

PositionEllipse position_ellipse(const PoseCovariance& c, double sigmas) noexcept {
  // [[a, b], [b, d]]: eigenvalues m +- r with m the mean of the diagonal,
  // r = hypot((a - d) / 2, b); the major axis at atan2(2b, a - d) / 2.
  const double mean = 0.5 * (c.xx_m2 + c.yy_m2);
  const double radius = std::hypot(0.5 * (c.xx_m2 - c.yy_m2), c.xy_m2);
  PositionEllipse e;
  e.major_m = sigmas * std::sqrt(std::max(0.0, mean + radius));
  e.minor_m = sigmas * std::sqrt(std::max(0.0, mean - radius));
  e.major_angle_rad = 0.5 * std::atan2(2.0 * c.xy_m2, c.xx_m2 - c.yy_m2);
  return e;
}

}  // namespace ddmr::estimation
