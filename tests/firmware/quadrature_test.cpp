#include "quadrature.hpp"

#include <gtest/gtest.h>

namespace ddmr::firmware {
namespace {

// Forward: A leads B. One electrical cycle (four edges) is four counts.
TEST(Quadrature, FourCountsPerCycleBothWays) {
  QuadratureCounter q{};
  quadrature_set(q, 0);
  const std::uint8_t forward[][2] = {{1, 0}, {1, 1}, {0, 1}, {0, 0}};
  for (int cycle = 0; cycle < 500; ++cycle) {
    for (const auto& s : forward)
      quadrature_step(q, s[0], s[1]);
  }
  EXPECT_EQ(q.count, 2000);  // 500 CPR x 4
  EXPECT_TRUE(quadrature_valid(q));
  for (int cycle = 0; cycle < 500; ++cycle) {
    for (int i = 3; i >= 0; --i) {
      const int prev = (i + 3) % 4;
      quadrature_step(q, forward[prev][0], forward[prev][1]);
    }
  }
  EXPECT_EQ(q.count, 0);
}

TEST(Quadrature, RepeatedAndImpossibleStatesCountNothing) {
  QuadratureCounter q{};
  quadrature_set(q, 0);
  quadrature_step(q, 0, 0);  // no change
  quadrature_step(q, 1, 1);  // both changed: a missed edge, ignored
  EXPECT_EQ(q.count, 0);
}

// The check word a reset relies on (boot_record.hpp): every step keeps it, any other write
// to the count breaks it.
TEST(Quadrature, EveryStepKeepsTheCountsCheck) {
  QuadratureCounter q{};
  quadrature_set(q, -5);
  EXPECT_TRUE(quadrature_valid(q));
  quadrature_step(q, 1, 0);
  EXPECT_EQ(q.count, -4);
  EXPECT_TRUE(quadrature_valid(q));
  q.count = 7;
  EXPECT_FALSE(quadrature_valid(q));
}

}  // namespace
}  // namespace ddmr::firmware
