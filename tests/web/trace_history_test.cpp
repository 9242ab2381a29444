#include "ddmr/web/trace_history.hpp"

#include <gtest/gtest.h>

namespace ddmr::web {
namespace {

telemetry::RobotState at(int k) {
  telemetry::RobotState s;
  s.t_s(0.02 * k);
  s.x_m(k);
  s.ref_y_m(-k);
  s.kd(2.0 * k);
  s.wheel_right_rad_s(3.0 * k);
  return s;
}

TEST(TraceHistory, KeepsEverySampleUpToItsCapacity) {
  TraceHistory h(8);
  for (int k = 0; k < 8; ++k) {
    h.add(at(k));
  }
  ASSERT_EQ(h.points().size(), 8u);
  EXPECT_EQ(h.stride(), 1u);
  EXPECT_DOUBLE_EQ(h.points()[5].x_m, 5.0);
  EXPECT_DOUBLE_EQ(h.points()[5].ref_y_m, -5.0);
  EXPECT_DOUBLE_EQ(h.points()[5].kd, 10.0);
  EXPECT_DOUBLE_EQ(h.points()[5].wheel_right_rad_s, 15.0);
}

TEST(TraceHistory, ThenTheWholeRunAtAnEvenCoarserSpacing) {
  TraceHistory h(8);
  for (int k = 0; k < 100; ++k) {
    h.add(at(k));
    ASSERT_LE(h.points().size(), 8u);
  }
  // 100 samples into 8 places: every 16th, from the first: 0, 16, ..., 96.
  EXPECT_EQ(h.stride(), 16u);
  ASSERT_EQ(h.points().size(), 7u);
  for (std::size_t i = 0; i < h.points().size(); ++i) {
    EXPECT_DOUBLE_EQ(h.points()[i].x_m, 16.0 * static_cast<double>(i));
  }
}

TEST(TraceHistory, ANewRunStartsANewTrace) {
  TraceHistory h(8);
  for (int k = 0; k < 20; ++k) {
    h.add(at(k));
  }
  h.add(at(0));  // time went back: another run with this id
  ASSERT_EQ(h.points().size(), 1u);
  EXPECT_EQ(h.stride(), 1u);
  h.add(at(1));
  EXPECT_EQ(h.points().size(), 2u);
}

}  // namespace
}  // namespace ddmr::web
