#include "ddmr/trajectory/nurbs_basis.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ddmr::trajectory {
namespace {

// The NURBS Book, Ex. 2.3 (and Fig. 2.6): U = {0,0,0,1,2,3,4,4,5,5,5}, p = 2, u = 5/2.
const std::vector<double> kKnots{0, 0, 0, 1, 2, 3, 4, 4, 5, 5, 5};
constexpr int kDegree = 2;
constexpr int kN = 7;  // 8 basis functions N0..N7

TEST(NurbsBasis, FindsTheSpanOfExample23) {
  EXPECT_EQ(find_span(kN, kDegree, 2.5, kKnots), 4);
  EXPECT_EQ(find_span(kN, kDegree, 0.0, kKnots), 2);
  EXPECT_EQ(find_span(kN, kDegree, 5.0, kKnots), kN);  // domain end
  EXPECT_EQ(find_span(kN, kDegree, 4.0, kKnots), 7);   // double knot: [4, 5) is span 7
}

TEST(NurbsBasis, BasisFunctionsOfExample23) {
  BasisRow n{};
  basis_functions(4, 2.5, kDegree, kKnots, n);
  EXPECT_NEAR(n[0], 1.0 / 8.0, 1e-15);  // N2,2
  EXPECT_NEAR(n[1], 6.0 / 8.0, 1e-15);  // N3,2
  EXPECT_NEAR(n[2], 1.0 / 8.0, 1e-15);  // N4,2
}

TEST(NurbsBasis, DerivativesOfExample23) {
  BasisDerivatives d{};
  basis_function_derivatives(4, 2.5, kDegree, 2, kKnots, d);
  EXPECT_NEAR(d[0][0], 1.0 / 8.0, 1e-15);
  EXPECT_NEAR(d[0][1], 6.0 / 8.0, 1e-15);
  EXPECT_NEAR(d[0][2], 1.0 / 8.0, 1e-15);
  EXPECT_NEAR(d[1][0], -0.5, 1e-15);
  EXPECT_NEAR(d[1][1], 0.0, 1e-15);
  EXPECT_NEAR(d[1][2], 0.5, 1e-15);
  // Second derivatives on [2,3): N2 = (3-u)^2/2 -> 1, N3 -> -2, N4 = (u-2)^2/2 -> 1.
  EXPECT_NEAR(d[2][0], 1.0, 1e-14);
  EXPECT_NEAR(d[2][1], -2.0, 1e-14);
  EXPECT_NEAR(d[2][2], 1.0, 1e-14);
}

TEST(NurbsBasis, PartitionOfUnityEverywhere) {
  for (double u = 0.0; u <= 5.0; u += 0.125) {
    const int span = find_span(kN, kDegree, u, kKnots);
    BasisDerivatives d{};
    basis_function_derivatives(span, u, kDegree, 3, kKnots, d);
    EXPECT_NEAR(d[0][0] + d[0][1] + d[0][2], 1.0, 1e-14) << "u=" << u;
    EXPECT_NEAR(d[1][0] + d[1][1] + d[1][2], 0.0, 1e-13) << "u=" << u;
    EXPECT_NEAR(d[3][0] + d[3][1] + d[3][2], 0.0, 1e-13) << "u=" << u;
  }
}

}  // namespace
}  // namespace ddmr::trajectory
