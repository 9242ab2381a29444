#include "ddmr/estimation/position_ellipse.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ddmr::estimation {
namespace {

TEST(PositionEllipse, AxisAlignedIsTheDiagonal) {
  PoseCovariance c;
  c.xx_m2 = 4e-6;  // 2 mm
  c.yy_m2 = 1e-6;  // 1 mm
  const PositionEllipse e = position_ellipse(c, 3.0);
  EXPECT_NEAR(e.major_m, 6e-3, 1e-12);
  EXPECT_NEAR(e.minor_m, 3e-3, 1e-12);
  EXPECT_NEAR(e.major_angle_rad, 0.0, 1e-12);
}

// diag(s1^2, s2^2) rotated by 30 deg: R diag R^T gives the entries; the decomposition must
// give back s1, s2 and the angle.
TEST(PositionEllipse, ARotatedEllipseComesBack) {
  const double a = std::numbers::pi / 6;
  const double s1 = 5e-3;
  const double s2 = 1e-3;
  const double c2 = std::cos(a) * std::cos(a);
  const double sn2 = std::sin(a) * std::sin(a);
  const double cs = std::cos(a) * std::sin(a);
  PoseCovariance c;
  c.xx_m2 = s1 * s1 * c2 + s2 * s2 * sn2;
  c.yy_m2 = s1 * s1 * sn2 + s2 * s2 * c2;
  c.xy_m2 = (s1 * s1 - s2 * s2) * cs;
  const PositionEllipse e = position_ellipse(c, 1.0);
  EXPECT_NEAR(e.major_m, s1, 1e-12);
  EXPECT_NEAR(e.minor_m, s2, 1e-12);
  EXPECT_NEAR(e.major_angle_rad, a, 1e-9);
}

TEST(PositionEllipse, ASingularBlockHasNoMinorAxis) {
  PoseCovariance c;
  c.xx_m2 = 1e-6;
  c.yy_m2 = 1e-6;
  c.xy_m2 = 1e-6;  // all along the diagonal x = y
  const PositionEllipse e = position_ellipse(c, 1.0);
  EXPECT_NEAR(e.major_m, std::sqrt(2e-6), 1e-12);
  EXPECT_NEAR(e.minor_m, 0.0, 1e-9);
  EXPECT_NEAR(e.major_angle_rad, std::numbers::pi / 4, 1e-12);
}

}  // namespace
}  // namespace ddmr::estimation
