#include "ddmr/trajectory/curve_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ddmr/trajectory/closest_point.hpp"
#include "ddmr/trajectory/curve_error.hpp"
#include "table_one.hpp"

namespace ddmr::trajectory {
namespace {

const std::vector<Eigen::Vector2d>& kTableI = test::table_one();

TEST(CurveBuilder, ControlPointsGiveClampedUniformKnots) {
  const NurbsCurve c = curve_from_control_points(kTableI, 3);
  const auto& u = c.knots();
  ASSERT_EQ(u.size(), kTableI.size() + 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(u[i], 0.0);
    EXPECT_EQ(u[u.size() - 1 - i], 1.0);
  }
  for (std::size_t i = 4; i + 4 < u.size(); ++i) {
    EXPECT_NEAR(u[i] - u[i - 1], 1.0 / 11.0, 1e-15);  // 10 interior knots, 11 spans
  }
  EXPECT_TRUE(c.point(0.0).isApprox(kTableI.front()));
  EXPECT_TRUE(c.point(1.0).isApprox(kTableI.back()));
}

TEST(CurveBuilder, InterpolatedCurvePassesThroughItsPoints) {
  // The curve must hit Q_k at its parameter u_k (eq. 9.5 chord length, 9.6 centripetal),
  // computed here from the points alone.
  std::vector<Eigen::Vector2d> q(kTableI.begin(), kTableI.end() - 1);  // A14 = A13 dropped
  for (auto param : {Parametrization::kChordLength, Parametrization::kCentripetal}) {
    const double exponent = param == Parametrization::kCentripetal ? 0.5 : 1.0;
    std::vector<double> ubar{0.0};
    double total = 0.0;
    for (std::size_t k = 1; k < q.size(); ++k) {
      total += std::pow((q[k] - q[k - 1]).norm(), exponent);
      ubar.push_back(total);
    }
    for (int degree : {2, 3, 5}) {
      std::vector<std::string> warnings;
      const NurbsCurve c = interpolate_points(kTableI, degree, param, warnings);
      ASSERT_EQ(warnings.size(), 1u);  // A14 repeats A13
      EXPECT_NE(warnings[0].find("point 14"), std::string::npos) << warnings[0];
      for (std::size_t k = 0; k < q.size(); ++k) {
        EXPECT_LT((c.point(ubar[k] / total) - q[k]).norm(), 1e-12)
            << "degree " << degree << " point A" << k + 1;
        EXPECT_LT(closest_point(c, q[k]).distance_m, 1e-9)
            << "degree " << degree << " point A" << k + 1;
      }
    }
  }
}

TEST(CurveBuilder, InterpolationHitsPointsAtTheirChordLengthParameters) {
  // Collinear, unevenly spaced points: chord-length parameters are 0, 0.1, 0.4, 1.
  const std::vector<Eigen::Vector2d> q{{0, 0}, {1, 0}, {4, 0}, {10, 0}};
  std::vector<std::string> warnings;
  const NurbsCurve c = interpolate_points(q, 2, Parametrization::kChordLength, warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_NEAR(c.point(0.1).x(), 1.0, 1e-12);
  EXPECT_NEAR(c.point(0.4).x(), 4.0, 1e-12);
}

TEST(CurveBuilder, TooFewDistinctPointsIsAnError) {
  std::vector<std::string> warnings;
  EXPECT_THROW((void)curve_from_control_points({{0, 0}, {1, 0}, {1, 0}, {1, 0}}, 3), CurveError);
  EXPECT_THROW((void)interpolate_points({{0, 0}, {1, 0}, {1, 0}}, 2, Parametrization::kChordLength,
                                        warnings),
               CurveError);
  try {
    (void)curve_from_control_points({{0, 0}, {1, 0}}, 3);
    FAIL();
  } catch (const CurveError& e) {
    EXPECT_STREQ(e.what(), "a degree-3 curve needs at least 4 distinct points, got 2");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)curve_from_control_points({{0, 0}, {1, nan}, {2, 0}}, 2), CurveError);
  EXPECT_THROW((void)curve_from_control_points(kTableI, 3, std::vector<double>(14, -1.0)),
               CurveError);
}

}  // namespace
}  // namespace ddmr::trajectory
