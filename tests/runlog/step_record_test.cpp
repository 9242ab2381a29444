#include "ddmr/runlog/step_record.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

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

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) {
    out.push_back(field);
  }
  return out;
}

// The estimate's covariance is the last six columns, by name, each in its own unit, after the
// columns an older log has (which keep their positions).
TEST(StepRecord, TheCovarianceColumnsComeLast) {
  const std::vector<std::string> header = split(std::string(csv_header()));
  ASSERT_GE(header.size(), 34u);
  EXPECT_EQ(header[27], "wheel_right") << "an older log's last column keeps its place";
  const std::vector<std::string> tail(header.end() - 6, header.end());
  EXPECT_EQ(tail,
            (std::vector<std::string>{"cov_xx", "cov_xy", "cov_yy", "cov_xt", "cov_yt", "cov_tt"}));
  loop::TrackingResult r;
  r.estimate.pose_covariance = {1e-6, -2e-7, 3e-6, 4e-8, -5e-8, 6e-5};
  const StepRecord rec = make_record(1.0, r, {}, {});
  std::ostringstream row;
  write_csv_row(row, rec);
  const std::vector<std::string> fields = split(row.str());
  ASSERT_EQ(fields.size(), header.size());
  const std::vector<double> expected{1e-6, -2e-7, 3e-6, 4e-8, -5e-8, 6e-5};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(std::stod(fields[header.size() - 6 + i]), expected[i]) << tail[i];
  }
}

}  // namespace
}  // namespace ddmr::runlog
