#include "ddmr/runlog/step_record.hpp"

#include <gtest/gtest.h>

namespace ddmr::runlog {
namespace {

// A report's pose is of the instant it was taken; the cycle that uses it is later. Its truth
// error is against the reference of that instant: a robot exactly on the path then is 0 off,
// however far the cycle's reference has moved on meanwhile.
TEST(StepRecord, TheTruthIsComparedWithTheReferenceOfItsOwnInstant) {
  loop::TrackingResult r;
  r.reference.x_m = 0.003;  // the cycle's: 10 ms later at 0.3 m/s along x
  r.reference.theta_rad = 0.0;
  trajectory::ReferenceSample then;
  then.x_m = 0.0;
  then.theta_rad = 0.0;
  const kinematics::Pose2 truth{0.0, 0.0, 0.0};
  const StepRecord late = make_record(1.0, r, truth, {}, &then);
  EXPECT_DOUBLE_EQ(late.position_error_m, 0.0);
  EXPECT_DOUBLE_EQ(late.reference.x_m, 0.003) << "the log keeps the reference the controller used";
  // Without an older instant (the simulator's truth is the step's own), the step's reference.
  const StepRecord same = make_record(1.0, r, truth, {});
  EXPECT_DOUBLE_EQ(same.position_error_m, 0.003);
  const kinematics::Pose2 turned{0.0, 0.0, 0.1};
  EXPECT_DOUBLE_EQ(make_record(1.0, r, turned, {}, &then).heading_error_rad, -0.1);
}

}  // namespace
}  // namespace ddmr::runlog
