#include "ddmr/trajectory/reference_table.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace ddmr::trajectory {
namespace {

ReferenceTable two_samples() {
  ReferenceSample a;
  a.x_m = 0.0;
  a.theta_rad = std::numbers::pi - 0.1;
  a.v_m_s = 1.0;
  ReferenceSample b = a;
  b.t_s = 1.0;
  b.x_m = 2.0;
  b.theta_rad = std::numbers::pi + 0.1;  // unwrapped
  b.v_m_s = 3.0;
  return ReferenceTable({a, b}, 1.0);
}

TEST(ReferenceTable, InterpolatesAndWrapsTheHeading) {
  const ReferenceTable t = two_samples();
  const ReferenceSample mid = t.sample(0.5);
  EXPECT_DOUBLE_EQ(mid.x_m, 1.0);
  EXPECT_DOUBLE_EQ(mid.v_m_s, 2.0);
  EXPECT_NEAR(mid.theta_rad, std::numbers::pi, 1e-12);
  EXPECT_NEAR(t.sample(0.75).theta_rad, -std::numbers::pi + 0.05, 1e-12);
}

TEST(ReferenceTable, HoldsTheEndPoseAtRest) {
  const ReferenceTable t = two_samples();
  const ReferenceSample after = t.sample(5.0);
  EXPECT_DOUBLE_EQ(after.x_m, 2.0);
  EXPECT_EQ(after.v_m_s, 0.0);
  EXPECT_EQ(after.omega_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(t.sample(-1.0).x_m, 0.0);
}

TEST(ReferenceTable, RejectsEmptyTables) {
  EXPECT_THROW(ReferenceTable({}, 1.0), std::invalid_argument);
  EXPECT_THROW(ReferenceTable({ReferenceSample{}}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ddmr::trajectory
