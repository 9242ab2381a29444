#include "ddmr/trajectory/limited_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ddmr/trajectory/curve_builder.hpp"
#include "ddmr/trajectory/curve_error.hpp"
#include "table_one.hpp"

namespace ddmr::trajectory {
namespace {

TEST(LimitedProfile, StraightLineIsATrapezoid) {
  // L = 3 m, v = 0.3 m/s, a = 0.5 m/s^2: T = L/v + v/a = 10.6 s.
  const NurbsCurve line = curve_from_control_points({{0, 0}, {1, 0}, {2, 0}, {3, 0}}, 3);
  SpeedLimits limits;
  limits.v_max_m_s = 0.3;
  limits.a_max_m_s2 = 0.5;
  limits.wheel_speed_max_rad_s = 100.0;
  const ReferenceTable table = make_limited_profile(line, limits, 0.001);
  EXPECT_NEAR(table.duration_s(), 10.6, 2e-3);
  EXPECT_EQ(table.samples().front().v_m_s, 0.0);
  EXPECT_EQ(table.samples().back().v_m_s, 0.0);
  EXPECT_NEAR(table.sample(0.3).v_m_s, 0.15, 1e-3);  // accelerating at 0.5 m/s^2
  EXPECT_NEAR(table.sample(5.0).v_m_s, 0.3, 1e-9);   // cruising
  EXPECT_NEAR(table.sample(0.3).x_m, 0.5 * 0.5 * 0.09, 1e-5);
  EXPECT_NEAR(table.samples().back().x_m, 3.0, 1e-12);
}

TEST(LimitedProfile, TightCornerReversesTheInnerWheelWithinTheWheelLimit) {
  // A quarter circle of radius R = 0.1 m < l = 0.15 m. The wheel limit binds:
  // v = r w_max / (1 + l/R) = 0.05 * 5 / 2.5 = 0.1 m/s, and the inner wheel turns at
  // (v/r)(1 - l/R) = -1 rad/s: backwards.
  const double radius = 0.1;
  const NurbsCurve arc = NurbsCurve::create(2, {{radius, 0}, {radius, radius}, {0, radius}},
                                            {1, std::sqrt(0.5), 1}, {0, 0, 0, 1, 1, 1});
  SpeedLimits limits;
  limits.v_max_m_s = 1.0;
  limits.a_max_m_s2 = 10.0;
  limits.a_lat_max_m_s2 = 100.0;
  limits.omega_max_rad_s = 100.0;
  limits.wheel_speed_max_rad_s = 5.0;
  limits.wheel_radius_m = 0.05;
  limits.half_track_m = 0.15;
  limits.ds_m = 0.0001;
  const ReferenceTable table = make_limited_profile(arc, limits, 0.0005);
  const ReferenceSample mid = table.sample(0.5 * table.duration_s());
  EXPECT_NEAR(mid.v_m_s, 0.1, 1e-6);
  EXPECT_NEAR(mid.omega_rad_s, 1.0, 1e-4);
  const double inner = (mid.v_m_s - limits.half_track_m * mid.omega_rad_s) / limits.wheel_radius_m;
  const double outer = (mid.v_m_s + limits.half_track_m * mid.omega_rad_s) / limits.wheel_radius_m;
  EXPECT_NEAR(inner, -1.0, 2e-3);
  EXPECT_NEAR(outer, 5.0, 2e-3);
  for (const auto& s : table.samples()) {
    const double peak = std::max(std::abs(s.v_m_s - 0.15 * s.omega_rad_s),
                                 std::abs(s.v_m_s + 0.15 * s.omega_rad_s)) /
                        0.05;
    ASSERT_LE(peak, 5.0 + 1e-6) << "t=" << s.t_s;
  }
}

TEST(LimitedProfile, RespectsEveryLimitOnTableI) {
  const NurbsCurve c = curve_from_control_points(test::table_one(), 3);
  SpeedLimits limits;  // defaults: 0.3 m/s, 0.5 m/s^2, 1 m/s^2 lateral, 2 rad/s, 10 rad/s
  const ReferenceTable table = make_limited_profile(c, limits, 0.001);
  const auto& s = table.samples();
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_LE(s[i].v_m_s, limits.v_max_m_s + 1e-9);
    ASSERT_LE(std::abs(s[i].omega_rad_s), limits.omega_max_rad_s * (1 + 1e-6) + 1e-9);
    ASSERT_LE(s[i].v_m_s * std::abs(s[i].omega_rad_s), limits.a_lat_max_m_s2 * (1 + 1e-3));
    if (i > 0) {
      const double a = (s[i].v_m_s - s[i - 1].v_m_s) / 0.001;
      ASSERT_LE(std::abs(a), limits.a_max_m_s2 * 1.01) << "t=" << s[i].t_s;
    }
  }
  EXPECT_EQ(s.front().v_m_s, 0.0);
  EXPECT_EQ(s.back().v_m_s, 0.0);
}

TEST(LimitedProfile, RejectsNonPositiveLimits) {
  const NurbsCurve line = curve_from_control_points({{0, 0}, {1, 0}, {2, 0}}, 2);
  SpeedLimits limits;
  limits.a_max_m_s2 = 0.0;
  EXPECT_THROW((void)make_limited_profile(line, limits, 0.001), CurveError);
}

}  // namespace
}  // namespace ddmr::trajectory
