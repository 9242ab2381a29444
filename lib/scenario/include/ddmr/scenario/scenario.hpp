#pragma once

// Everything one YAML file configures, for `ddmr sim` and `ddmr run` alike.
// docs/config.md documents every field; ddmr::config::load_scenario fills it.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ddmr/control/controller_config.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/kinematics/diff_drive.hpp"
#include "ddmr/kinematics/pose.hpp"
#include "ddmr/kinematics/robot_description.hpp"
#include "ddmr/loop/tracking_step.hpp"
#include "ddmr/plant/realistic_plant.hpp"
#include "ddmr/trajectory/curve_builder.hpp"
#include "ddmr/trajectory/limited_profile.hpp"

namespace ddmr::scenario {

struct TrajectoryConfig {
  enum class Mode { kControlPoints, kInterpolate };
  Mode mode = Mode::kControlPoints;
  int degree = 3;
  trajectory::Parametrization parametrization = trajectory::Parametrization::kChordLength;
  std::vector<Eigen::Vector2d> points;
  std::vector<double> weights;  ///< control_points mode only; empty = all 1
  /// `trajectory.offset_m`: added to every point, so the whole path (and the robot's start)
  /// moves by it in the world frame; a fleet runs one path side by side (scripts/fleet-sim).
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
};

struct ProfileConfig {
  enum class Kind { kPaper, kLimited };
  Kind kind = Kind::kPaper;
  /// v_max applies to both kinds; the rest to `limited` (the wheel limit and geometry come
  /// from the RobotDescription).
  trajectory::SpeedLimits limits;
  /// The limited profile plans with this fraction of the robot's wheel-speed limit, so
  /// that the feedback keeps headroom at the corners where the faster wheel is the limit.
  double wheel_speed_fraction = 0.8;
  double table_period_s = 0.001;
};

enum class PlantKind { kIdeal, kRealistic };

/// Where the controller's state comes from. kAuto: the ground truth on the ideal plant
/// (the paper's simulation), odometry + IMU on every other plant.
enum class StateSource { kAuto, kGroundTruth, kOdometry };

struct SimConfig {
  kinematics::Pose2 initial_offset;  ///< start pose minus the reference's first pose (world)
  double settle_s = 0.0;             ///< extra time simulated after the reference ends
  StateSource state_source = StateSource::kAuto;
  bool contour_error = true;  ///< compute the contour error (costs a projection per step)
};

/// `ddmr run`: the real-time app (ignored by `ddmr sim`).
struct RunConfig {
  /// What releases the control cycle (`run.cycle`): kTimer, the control period's clock;
  /// kSensor, each sensor report (control_rate_hz must equal the backend's report rate), with
  /// the timer as a watchdog 1.5 periods after the last report.
  enum class Cycle { kTimer, kSensor };
  Cycle cycle = Cycle::kTimer;
  int control_priority = 80;  ///< SCHED_FIFO priority of the control thread
  int control_cpu = 1;        ///< pin the control thread to this CPU (-1: any)
  bool require_rt = false;    ///< refusal of SCHED_FIFO or mlockall is fatal
  bool lock_memory = true;    ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  bool hold_cpu_dma_latency = false;
  double link_timeout_s = 0.25;  ///< no sensor frame for this long: zero command, fault
  double max_outage_s = 30.0;    ///< a lost link not back within this ends the run
  double link_degraded_s = 0.05;
  double start_timeout_s = 5.0;  ///< no first sensor frame within this: fault
  double settle_s = 0.5;         ///< keep controlling at rest after the reference ends
  double status_period_s = 1.0;
  std::size_t telemetry_queue = 4096;
  /// The deadman (docs/security.md): > 0, the robot holds (zero command) while no operator
  /// heartbeat arrived within this long, and resumes only by command. 0: off.
  double operator_heartbeat_s = 0.0;
  /// `run.unsecured_commands` (docs/security.md): what the robot takes from an
  /// unauthenticated sender, i.e. from anyone on an unsecured domain. kStopOnly: stop, e-stop
  /// and pause (a stop must be easy), never reset, resume or heartbeats (releasing an e-stop
  /// is a deliberate act at the machine). kAll: every command.
  enum class UnsecuredCommands { kStopOnly, kAll };
  UnsecuredCommands unsecured_commands = UnsecuredCommands::kStopOnly;
};

/// The wheel board behind the HAL.
struct HalConfig {
  static constexpr std::string_view kSimulated = "simulated";
  static constexpr std::string_view kSerial = "serial";
  /// The names `hal.backend` accepts. The config layer cannot see the HAL, so the schema's
  /// list is here; `ddmr run`'s backend registry (lib/runtime/src/hal_backends.cpp) has one
  /// factory per name, and a static_assert there fails the build when the two disagree.
  static constexpr std::array<std::string_view, 2> kBackends{kSimulated, kSerial};
  std::string backend{kSimulated};  ///< one of kBackends
  std::string device;               ///< serial: the port, e.g. /dev/serial/by-id/usb-Arduino...
  int baud = 115200;                ///< serial
  double hello_timeout_s = 2.5;     ///< serial: wait this long for HELLO after opening
  double report_rate_hz = 200.0;    ///< simulated: sensor report rate of the board
  double link_latency_s = 0.002;    ///< simulated: one-way latency of the serial link
  /// serial (`hal.serial.report_rate_hz`): the SENSOR_REPORT rate the board is expected to
  /// announce in its HELLO, 1..1000 Hz (the firmware's period is whole milliseconds; the
  /// production firmware sends 100 Hz). The host compares the HELLO against it.
  int serial_report_rate_hz = 100;
};

/// `ddmr run`'s DDS telemetry (docs/telemetry.md).
struct TelemetryConfig {
  bool dds = true;
  int domain_id = 0;
  std::string robot_id = "ddmr";
  double state_rate_hz = 50.0;  ///< robot-state topic rate, up to the loop rate
  std::string profile_file;     ///< Fast DDS XML profile, relative to the config file
  bool ros2_compat = false;
  /// `telemetry.discovery_server`: "IPV4:PORT" of a Fast DDS Discovery Server (server id 0);
  /// empty: simple discovery (multicast). Not with `keystore` (Fast DDS 2.9 cannot secure it).
  std::string discovery_server;
  /// DDS Security (`telemetry.security`, docs/security.md): the keystore (relative to the
  /// config file) and this robot's enclave in it. Empty keystore: plain DDS.
  std::string keystore;
  std::string enclave;
  /// `telemetry.duplicate_robot_id`: false (refuse): `ddmr run` does not start when another
  /// robot on the domain has this robot_id; true (warn): it starts and warns loudly. Its
  /// default is refuse when `robot_id` is written, warn when it is left at "ddmr" (the id
  /// every unconfigured robot and test run shares).
  bool warn_on_duplicate_robot_id = false;
  /// The file wrote `duplicate_robot_id` (so `ddmr run --robot-id` keeps its choice; else a
  /// robot named on the command line refuses a duplicate, as one named in the file does).
  bool duplicate_robot_id_written = false;
};

struct Scenario {
  std::string source;  ///< the file it came from, for messages
  /// The control rate (`control_rate_hz`), one for `ddmr sim` and `ddmr run` alike: the
  /// period of the tracking step. `ddmr run` takes at most 1000 Hz.
  double control_rate_hz = 100.0;
  kinematics::RobotDescription robot;  ///< the one description of the robot
  TrajectoryConfig trajectory;
  ProfileConfig profile;
  control::ControllerConfig controller;
  loop::TrackingOptions tracking;  ///< the feed-forward lead (YAML: controller.feedforward_lead_s)
  /// `controller.prediction.latency_periods`: the predictor's latency in control periods,
  /// which set_control_rate_hz() keeps true at any rate (tracking.prediction.latency_s is
  /// then this over the rate). Empty when the file gives latency_s in seconds.
  std::optional<int> prediction_latency_periods;
  /// `controller.prediction.latency_s: auto`: `ddmr run` measures the command latency and the
  /// prediction takes it once the run has settled (lib/runtime/.../prediction_latency.hpp);
  /// until then it is one period (prediction_latency_periods is 1). `ddmr sim` takes the
  /// simulated plant's (plant.command_latency_steps periods), which it knows.
  bool prediction_latency_auto = false;
  PlantKind plant = PlantKind::kIdeal;
  plant::RealisticPlantParams realistic;
  estimation::EstimatorConfig estimator;
  SimConfig sim;
  RunConfig run;
  HalConfig hal;
  TelemetryConfig telemetry;

  /// The control rate, and the predictor's latency with it when it is given in periods:
  /// `--rate-hz` cannot leave the prediction a period off.
  void set_control_rate_hz(double rate_hz) noexcept {
    control_rate_hz = rate_hz;
    if (prediction_latency_periods) {
      tracking.prediction.latency_s = *prediction_latency_periods / rate_hz;
    }
  }
};

}  // namespace ddmr::scenario
