#include "ddmr/trajectory/curve_span.hpp"

#include <gtest/gtest.h>

#include <random>

#include "de_boor.hpp"
#include "random_curves.hpp"

namespace ddmr::trajectory {
namespace {

// The spans must reproduce the curve: C = (wx, wy)/w and dC/du = (nx, ny) / (w^2 du/dt),
// against the tests' own de Boor evaluation, on random curves of every degree.
TEST(CurveSpan, ReproducesTheCurveAndItsTangent) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 40; ++i) {
    const test::RandomCurve rc = test::random_curve(rng, i);
    const NurbsCurve& c = rc.curve;
    const std::vector<CurveSpan> spans = curve_spans(c);
    ASSERT_FALSE(spans.empty());
    EXPECT_EQ(spans.front().u0, c.u_min()) << rc.description;
    EXPECT_EQ(spans.back().u1, c.u_max()) << rc.description;
    for (std::size_t k = 0; k < spans.size(); ++k) {
      const CurveSpan& s = spans[k];
      if (k > 0) {
        EXPECT_EQ(s.u0, spans[k - 1].u1) << rc.description;
      }
      for (double t : {0.0, 0.3, 0.5, 0.9, 1.0}) {
        const double u = s.u0 + t * (s.u1 - s.u0);
        // Inside the span: from above at its start, from below at its end.
        const test::Jet jet = test::de_boor_jet(c, u, t < 0.5 ? +1 : -1);
        const double w = s.w(t);
        const Eigen::Vector2d p(s.wx(t) / w, s.wy(t) / w);
        const Eigen::Vector2d d(s.nx(t) / (w * w * (s.u1 - s.u0)),
                                s.ny(t) / (w * w * (s.u1 - s.u0)));
        const double scale = 1.0 + jet.d1.norm();
        EXPECT_LT((p - jet.p).norm(), 1e-12) << rc.description << " span " << k << " t " << t;
        EXPECT_LT((d - jet.d1).norm(), 1e-10 * scale)
            << rc.description << " span " << k << " t " << t;
        EXPECT_GT(w, 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace ddmr::trajectory
