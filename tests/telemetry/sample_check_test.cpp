#include "ddmr/telemetry/sample_check.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace ddmr::telemetry {
namespace {

constexpr std::uint64_t kNow = 1'766'300'000'000'000'000ull;  // 2025-12-21, in ns

RobotState good_state() {
  RobotState s;
  s.robot_id("robot-01");
  s.stamp_ns(kNow);
  s.run_state(RUN_STATE_TRACKING);
  s.link_health(LINK_HEALTH_OK);
  return s;
}

TEST(SampleCheck, AGoodSampleOfEachTypePasses) {
  EXPECT_EQ(sample_problem(good_state(), kNow), "");
  LoopStats l;
  l.robot_id("robot-01");
  l.stamp_ns(kNow);
  EXPECT_EQ(sample_problem(l, kNow), "");
  Event e;
  e.robot_id("robot-01");
  e.text("trajectory completed at t = 66.00 s");
  e.kind(EVENT_KIND_ESTIMATE_RECOVERED);  // the last enumerator is inside the enum
  EXPECT_EQ(sample_problem(e, kNow), "");
  Command c;
  c.robot_id("robot-01");
  EXPECT_EQ(sample_problem(c, kNow), "");
}

TEST(SampleCheck, IdsFollowTheConfiguredIdRule) {
  for (const std::string& id :
       {std::string(256, 'a'), std::string(4096, 'a'), std::string(), std::string("a b"),
        std::string("a\nb"), std::string("\x1b[2K"), std::string("a\0b", 3)}) {
    RobotState s = good_state();
    s.robot_id(id);
    const std::string why = sample_problem(s, kNow);
    EXPECT_EQ(why.rfind("robot_id: ", 0), 0u) << why;
    Command c;
    c.robot_id(id);
    EXPECT_NE(sample_problem(c, kNow), "");
  }
  RobotState s = good_state();
  s.robot_id(std::string(255, 'a'));  // the longest id the rule allows
  EXPECT_EQ(sample_problem(s, kNow), "");
}

TEST(SampleCheck, EnumsOutsideTheIdlAreRejected) {
  RobotState s = good_state();
  s.run_state(static_cast<RunState>(RUN_STATE_STOPPED + 1));
  EXPECT_EQ(sample_problem(s, kNow), "run_state: 8 is outside the IDL enum (0..7)");
  s = good_state();
  s.link_health(static_cast<LinkHealth>(77));
  EXPECT_EQ(sample_problem(s, kNow), "link_health: 77 is outside the IDL enum (0..2)");
  Event e;
  e.robot_id("r");
  e.kind(static_cast<EventKind>(EVENT_KIND_ESTIMATE_RECOVERED + 1));
  EXPECT_EQ(sample_problem(e, kNow), "kind: 14 is outside the IDL enum (0..13)");
  LoopStats l;
  l.robot_id("r");
  l.link_state(static_cast<LinkState>(4));
  EXPECT_EQ(sample_problem(l, kNow), "link_state: 4 is outside the IDL enum (0..3)");
}

TEST(SampleCheck, NumbersMustBeFinite) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    RobotState s = good_state();
    s.wheel_right_rad_s(bad);
    EXPECT_EQ(sample_problem(s, kNow), "wheel_right_rad_s: not a finite number");
    LoopStats l;
    l.robot_id("r");
    l.exec_max_us(bad);
    EXPECT_EQ(sample_problem(l, kNow), "exec_max_us: not a finite number");
  }
}

TEST(SampleCheck, StampsMayLagButNotLeadByADay) {
  RobotState s = good_state();
  s.stamp_ns(kNow + kStampAheadMaxNs);  // exactly a day ahead: a clock error
  EXPECT_EQ(sample_problem(s, kNow), "");
  s.stamp_ns(kNow + kStampAheadMaxNs + 1);
  EXPECT_NE(sample_problem(s, kNow), "");
  s.stamp_ns(0);  // a robot that booted without a clock
  EXPECT_EQ(sample_problem(s, kNow), "");
}

TEST(SampleCheck, EventTextsAreBounded) {
  Event e;
  e.robot_id("r");
  e.text(std::string(kEventTextMaxBytes, 'x'));
  EXPECT_EQ(sample_problem(e, kNow), "");
  e.text(std::string(kEventTextMaxBytes + 1, 'x'));
  EXPECT_EQ(sample_problem(e, kNow), "text: 1025 bytes, at most 1024");
  // Found by the fuzzer: a text with a NUL inside decodes, but is not one string.
  e.text(std::string("ok\0forged", 9));
  EXPECT_EQ(sample_problem(e, kNow), "text: a NUL byte at 2");
}

// A plausible covariance: 2 mm and 1 mm, 10 mrad, correlated but positive definite.
RobotState with_covariance() {
  RobotState s = good_state();
  s.cov_xx_m2(4e-6);
  s.cov_yy_m2(1e-6);
  s.cov_theta_theta_rad2(1e-4);
  s.cov_xy_m2(1e-6);           // correlation 0.5
  s.cov_x_theta_m_rad(-1e-5);  // -0.5
  s.cov_y_theta_m_rad(0.0);
  return s;
}

TEST(SampleCheck, ACovarianceMustBeFiniteAndPositiveSemiDefinite) {
  EXPECT_EQ(sample_problem(with_covariance(), kNow), "");
  RobotState s = with_covariance();
  s.cov_yy_m2(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(sample_problem(s, kNow), "cov_yy_m2: not a finite number");
  s = with_covariance();
  s.cov_theta_theta_rad2(-1e-12);
  EXPECT_EQ(sample_problem(s, kNow), "cov_theta_theta_rad2: a negative variance");
  // |xy| > sqrt(xx yy): a correlation of 1.5.
  s = with_covariance();
  s.cov_xy_m2(3e-6);
  EXPECT_EQ(sample_problem(s, kNow),
            "covariance: not positive semi-definite (an entry beyond its two variances)");
  // Each correlation 0.9 but x, y, theta pairwise 0.9, 0.9 and -0.9: det = 1 - 3 (0.81)
  // - 2 (0.729) < 0, though each 2x2 is positive.
  s = with_covariance();
  s.cov_xy_m2(0.9 * 2e-3 * 1e-3);
  s.cov_x_theta_m_rad(0.9 * 2e-3 * 1e-2);
  s.cov_y_theta_m_rad(-0.9 * 1e-3 * 1e-2);
  EXPECT_EQ(sample_problem(s, kNow),
            "covariance: not positive semi-definite (a negative determinant)");
  // A zero variance admits no covariance with it; all zero (a known start) is fine.
  s = with_covariance();
  s.cov_yy_m2(0.0);
  s.cov_xy_m2(1e-7);
  EXPECT_NE(sample_problem(s, kNow), "");
  EXPECT_EQ(sample_problem(good_state(), kNow), "");
  // Rounding: a correlation of exactly 1 (a singular, valid covariance) passes.
  s = with_covariance();
  s.cov_xy_m2(2e-6);
  s.cov_x_theta_m_rad(0.0);
  EXPECT_EQ(sample_problem(s, kNow), "");
  // Huge and tiny variances: a correlation of 2 at 1e300 each (whose product overflows) is
  // refused; a correlation of 0.5 at 1e-170 each (whose product underflows) passes.
  s = good_state();
  s.cov_xx_m2(1e300);
  s.cov_yy_m2(1e300);
  s.cov_xy_m2(2e300);
  EXPECT_EQ(sample_problem(s, kNow),
            "covariance: not positive semi-definite (an entry beyond its two variances)");
  s = good_state();
  s.cov_xx_m2(1e-170);
  s.cov_yy_m2(1e-170);
  s.cov_xy_m2(0.5e-170);
  EXPECT_EQ(sample_problem(s, kNow), "");
}

}  // namespace
}  // namespace ddmr::telemetry
