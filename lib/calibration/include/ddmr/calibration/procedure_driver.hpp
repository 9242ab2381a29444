#pragma once

// Drives the robot through a calibration plan one control period at a time and records what
// its sensors say. It sees only what the real robot reports (counts, IMU yaw), so the same
// driver can run on `ddmr run`'s control thread: after construction step() never allocates,
// locks or blocks. In `ddmr calibrate` it drives the simulated plant (SimulatedCalibration).
//
// The legs are open loop in time (the commanded speeds through the inverse kinematics of the
// geometry the robot believes), except that a straight leg holds the IMU heading it started
// with. How far each leg really went does not matter: the record is what was measured.

#include <cstdint>
#include <vector>

#include "ddmr/calibration/calibration_record.hpp"
#include "ddmr/calibration/procedure.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/kinematics/pose.hpp"
#include "ddmr/kinematics/robot_description.hpp"

namespace ddmr::calibration {

class ProcedureDriver {
 public:
  struct Output {
    kinematics::WheelSpeeds command;
    int rest_closed = -1;   ///< index of the stop that ended with this reading, else -1
    bool finished = false;  ///< the plan is over: the record is complete
  };

  /// Start-up only (allocates the record). `robot` is the robot as the software believes it
  /// (its control_geometry() and wheel limit) and its encoders.
  ProcedureDriver(const ProcedureConfig& config, const kinematics::RobotDescription& robot);

  /// One control period with the newest reading; its t_s is the robot's clock (the first
  /// reading is the start of the plan). Real-time safe.
  [[nodiscard]] Output step(const estimation::EstimatorInput& reading) noexcept;

  [[nodiscard]] const CalibrationRecord& record() const noexcept { return record_; }
  [[nodiscard]] double duration_s() const noexcept { return duration_s_; }

 private:
  /// Shifted sums (about the first sample) so that a yaw of tens of radians keeps its
  /// millirad scatter.
  struct Accumulator {
    int n = 0;
    double t0 = 0.0, yaw0 = 0.0, sum_t = 0.0, sum_yaw = 0.0, sum_yaw2 = 0.0;
    void add(double t_s, double yaw_rad) noexcept;
    [[nodiscard]] YawWindow window() const noexcept;
  };

  void close_rest() noexcept;

  ProcedureConfig config_;
  kinematics::DiffDriveGeometry geometry_;
  double wheel_speed_max_rad_s_;
  std::vector<Segment> plan_;
  double duration_s_ = 0.0;
  CalibrationRecord record_;

  bool started_ = false;
  bool finished_ = false;
  double t_start_s_ = 0.0;
  std::size_t segment_ = 0;
  int rest_ = 0;  ///< index of the current or next stop
  bool have_yaw_ = false;
  double last_yaw_rad_ = 0.0;
  double yaw_unwrapped_rad_ = 0.0;
  double heading_target_rad_ = 0.0;
  Accumulator first_, second_;
  bool rest_counts_set_ = false;
  std::int64_t rest_left0_ = 0, rest_right0_ = 0, rest_spread_ = 0;
  std::int64_t last_left_ = 0, last_right_ = 0;
};

}  // namespace ddmr::calibration
