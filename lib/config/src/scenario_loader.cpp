#include "ddmr/config/scenario_loader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <optional>
#include <sstream>
#include <vector>

#include "ddmr/control/controller_registry.hpp"
#include "ddmr/scenario/discovery_server.hpp"
#include "ddmr/scenario/robot_id.hpp"
#include "ddmr/scenario/scenario_builder.hpp"
#include "ddmr/security/keystore.hpp"
#include "ddmr/trajectory/arc_length.hpp"
#include "ddmr/trajectory/curve_error.hpp"
#include "ddmr/trajectory/paper_profile.hpp"
#include "ddmr/trajectory/work_bounds.hpp"
#include "yaml_map_reader.hpp"

namespace ddmr::config {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

// Physical bounds of the schema (docs/config.md). A value beyond one is not a robot this
// code can drive, almost always a unit slip, and is refused with the reason.

/// Full PWM at the wheel: the firmware's wheel loop feeds forward 1/30 duty per rad/s
/// (WheelPi in firmware/src/main.cpp; firmware/README.md, "Tuning the wheel loop"), that is,
/// duty 1 gives about 30 rad/s with no load, and less under load. A higher speed limit lets
/// the host command speeds at which the board's PI sits at full duty and cannot follow. The
/// realistic plant has no limit of its own: it takes robot.wheel_speed_max_rad_s.
constexpr double kFullPwmWheelSpeedRadS = 30.0;

/// A DC wheel motor at full duty from rest accelerates at about no-load speed / time
/// constant: 30 rad/s / 0.04 s = 750 rad/s^2 for the board's motors (the firmware-in-the-loop
/// ones, 28 rad/s and 40 ms, give 700). At the paper's r = 0.0475 m, 1000 rad/s^2 is also
/// 47.5 m/s^2 (about 5 g) at the ground, far beyond what a tyre's friction can transmit.
constexpr double kMaxWheelAccelRadS2 = 1000.0;

/// Tangential and lateral accelerations of the robot are carried by tyre friction, at most
/// about 1.5 g on any floor; 50 m/s^2 (about 5 g) leaves room for any real robot and catches
/// mm/s^2 or cm/s^2 written as m/s^2.
constexpr double kMaxGroundAccelMS2 = 50.0;

/// The densest wheel encoder in practice, a 20-bit (2^20 counts) absolute encoder behind a
/// 10:1 gearbox, gives about 1e7 counts per wheel revolution; more is a unit slip (counts per
/// metre, a stray exponent). The HELLO's u32 counts_per_rev holds it.
constexpr double kMaxEncoderCountsPerRev = 1e7;

/// The farthest a point of the path may lie from the origin, as for trajectory.offset_m:
/// 10 km is beyond any floor a robot tracks a path on, and keeps every length the planners
/// sum far from overflow (a point at 1e300 made them run without end).
constexpr double kMaxPointCoordinateM = 1e4;

/// The most points a trajectory may have: interpolation solves a dense system of one row
/// per point (1000 points take well under a second); a path of more is a generated file
/// that should be cut or thinned.
constexpr std::size_t kMaxTrajectoryPoints = 1000;

/// The longest a wheel may take to reach robot.wheel_speed_max_rad_s from rest at
/// robot.wheel_accel_max_rad_s2: beyond it the robot does not move within a run (1e-300
/// rad/s^2 never moved at all).
constexpr double kMaxWheelSpinUpS = 60.0;

/// The shortest deadman: an operator's heartbeats cross DDS (milliseconds) from a person's
/// or a script's loop; a shorter window holds the robot between any two of them.
constexpr double kMinOperatorHeartbeatS = 0.1;

/// The finest plant integration step: below 10 microseconds the realistic plant's
/// sub-steps (one control period / integration_step_s each) cost more than they resolve.
constexpr double kMinIntegrationStepS = 1e-5;

std::string str(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// A number in `range` and at most `limit`, where `why` gives the physical reason for it.
double limited_number(YamlMapReader& r, const std::string& key, double fallback, Range range,
                      double limit, const std::string& why) {
  const double value = r.number(key, fallback, range);
  if (value > limit) {
    r.fail(r.node(key, true), r.key_path(key),
           "value " + str(value) + " is above " + str(limit) + ": " + why);
  }
  return value;
}

/// A calibrated value differs from the as-built one by the wheel's manufacturing tolerance,
/// tyre wear and load, a few per cent; two thirds or one and a half times it is not this
/// robot (most likely a unit slip).
constexpr double kMaxCalibratedRatio = 1.5;

/// robot.calibrated: what `ddmr calibrate` measured; each key defaults to the as-built value.
kinematics::DiffDriveGeometry read_calibrated(YamlMapReader r,
                                              const kinematics::DiffDriveGeometry& built) {
  const auto near_built = [&](const std::string& key, double built_value, const char* built_key) {
    const double value = r.number(key, built_value, {0.0, 5.0, true});
    if (value > built_value * kMaxCalibratedRatio || value < built_value / kMaxCalibratedRatio) {
      r.fail(r.node(key, true), r.key_path(key),
             "value " + str(value) + " is outside " + str(built_value / kMaxCalibratedRatio) +
                 " .. " + str(built_value * kMaxCalibratedRatio) + " (robot." + built_key +
                 " / 1.5 .. x 1.5): not a calibration of this robot; check the units and the "
                 "as-built value");
    }
    return value;
  };
  kinematics::DiffDriveGeometry g = built;
  g.wheel_radius_left_m = near_built("wheel_radius_left_m", built.wheel_radius_m, "wheel_radius_m");
  g.wheel_radius_right_m =
      near_built("wheel_radius_right_m", built.wheel_radius_m, "wheel_radius_m");
  g.wheel_separation_m =
      near_built("wheel_separation_m", built.wheel_separation_m, "wheel_separation_m");
  r.finish();
  return g;
}

void read_robot(YamlMapReader r, kinematics::RobotDescription& robot) {
  // From a millimetre's wheel and a centimetre's track (the smallest robots'): below, a
  // unit slip, and a turn rate that divides by almost nothing.
  robot.geometry.wheel_radius_m = r.number("wheel_radius_m", std::nullopt, {1e-3, 1.0});
  robot.geometry.wheel_separation_m = r.number("wheel_separation_m", std::nullopt, {1e-2, 5.0});
  robot.wheel_speed_max_rad_s = limited_number(
      r, "wheel_speed_max_rad_s", robot.wheel_speed_max_rad_s, kPositive, kFullPwmWheelSpeedRadS,
      "full PWM gives about 30 rad/s at the wheel (the firmware's feed-forward is 1/30 duty per "
      "rad/s), so the board could not follow faster commands");
  robot.wheel_accel_max_rad_s2 = limited_number(
      r, "wheel_accel_max_rad_s2", robot.wheel_accel_max_rad_s2, kPositive, kMaxWheelAccelRadS2,
      "a wheel motor at full duty from rest reaches about 750 rad/s^2 (30 rad/s "
      "no-load, 40 ms time constant)");
  if (const double floor = robot.wheel_speed_max_rad_s / kMaxWheelSpinUpS;
      robot.wheel_accel_max_rad_s2 < floor) {
    r.fail(r.node("wheel_accel_max_rad_s2", true), r.key_path("wheel_accel_max_rad_s2"),
           "value " + str(robot.wheel_accel_max_rad_s2) + " is below " + str(floor) +
               ": the wheels would take " +
               str(robot.wheel_speed_max_rad_s / robot.wheel_accel_max_rad_s2) +
               " s to reach wheel_speed_max_rad_s (" + str(robot.wheel_speed_max_rad_s) +
               " rad/s); at least wheel_speed_max_rad_s / 60 s");
  }
  // A count of encoder edges: a whole number, kept a double because the estimator divides by it.
  robot.encoder_counts_per_rev = r.number("encoder_counts_per_rev", robot.encoder_counts_per_rev);
  const YAML::Node counts = r.node("encoder_counts_per_rev", true);
  if (robot.encoder_counts_per_rev < 1.0 ||
      robot.encoder_counts_per_rev != std::floor(robot.encoder_counts_per_rev)) {
    r.fail(counts, r.key_path("encoder_counts_per_rev"),
           "expected a whole number of counts >= 1, got " + str(robot.encoder_counts_per_rev));
  }
  if (robot.encoder_counts_per_rev > kMaxEncoderCountsPerRev) {
    r.fail(counts, r.key_path("encoder_counts_per_rev"),
           "value " + str(robot.encoder_counts_per_rev) + " is above " +
               str(kMaxEncoderCountsPerRev) +
               ": no wheel encoder resolves that finely (a 20-bit encoder behind a 10:1 gearbox "
               "gives about 1e7); check the units");
  }
  if (r.has("calibrated")) {
    robot.calibrated = read_calibrated(r.map("calibrated", false), robot.geometry);
  }
  r.finish();
}

std::vector<Eigen::Vector2d> read_points(YamlMapReader& r) {
  const YAML::Node n = r.node("points", false);
  if (!n.IsSequence()) {
    r.fail(n, r.key_path("points"), "expected a sequence of [x, y] pairs");
  }
  if (n.size() > kMaxTrajectoryPoints) {
    r.fail(n, r.key_path("points"),
           std::to_string(n.size()) + " points; at most " + std::to_string(kMaxTrajectoryPoints) +
               " (interpolation solves a dense system of one row per point)");
  }
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node p = n[i];
    const std::string key = r.key_path("points") + "[" + std::to_string(i) + "]";
    double x = 0.0;
    double y = 0.0;
    if (!p.IsSequence() || p.size() != 2 || !YAML::convert<double>::decode(p[0], x) ||
        !YAML::convert<double>::decode(p[1], y) || !std::isfinite(x) || !std::isfinite(y) ||
        std::abs(x) > kMaxPointCoordinateM || std::abs(y) > kMaxPointCoordinateM) {
      r.fail(p, key, "expected a pair of finite numbers [x, y] in metres, each |v| <= 1e4");
    }
    points.emplace_back(x, y);
  }
  return points;
}

void read_trajectory(YamlMapReader r, scenario::TrajectoryConfig& t) {
  const std::string mode = r.choice("mode", "control_points", {"control_points", "interpolate"});
  t.mode = mode == "interpolate" ? scenario::TrajectoryConfig::Mode::kInterpolate
                                 : scenario::TrajectoryConfig::Mode::kControlPoints;
  t.degree = static_cast<int>(r.integer("degree", 3, 1, 9));
  const std::string param =
      r.choice("parametrization", "chord_length", {"chord_length", "centripetal"});
  t.parametrization = param == "centripetal" ? trajectory::Parametrization::kCentripetal
                                             : trajectory::Parametrization::kChordLength;
  t.points = read_points(r);
  if (r.has("offset_m")) {
    const YAML::Node o = r.node("offset_m", true);
    double x = 0.0;
    double y = 0.0;
    if (!o.IsSequence() || o.size() != 2 || !YAML::convert<double>::decode(o[0], x) ||
        !YAML::convert<double>::decode(o[1], y) || !std::isfinite(x) || !std::isfinite(y) ||
        std::abs(x) > kMaxPointCoordinateM || std::abs(y) > kMaxPointCoordinateM) {
      r.fail(o, r.key_path("offset_m"),
             "expected a pair of finite numbers [x, y] in metres, each |v| <= 1e4");
    }
    t.offset_m = {x, y};
  }
  if (r.has("weights")) {
    const YAML::Node w = r.node("weights", true);
    if (!w.IsSequence() || w.size() != t.points.size()) {
      r.fail(
          w, r.key_path("weights"),
          "expected a sequence of " + std::to_string(t.points.size()) + " weights, one per point");
    }
    for (std::size_t i = 0; i < w.size(); ++i) {
      double v = 0.0;
      if (!YAML::convert<double>::decode(w[i], v) || !std::isfinite(v) || v <= 0.0) {
        r.fail(w[i], r.key_path("weights") + "[" + std::to_string(i) + "]",
               "weights must be finite numbers > 0");
      }
      t.weights.push_back(v);
    }
    if (t.mode == scenario::TrajectoryConfig::Mode::kInterpolate) {
      r.fail(w, r.key_path("weights"), "weights apply to mode control_points only");
    }
  }
  r.finish();
}

void read_profile(YamlMapReader r, scenario::ProfileConfig& p) {
  const std::string kind = r.choice("kind", "paper", {"paper", "limited"});
  p.kind = kind == "limited" ? scenario::ProfileConfig::Kind::kLimited
                             : scenario::ProfileConfig::Kind::kPaper;
  p.limits.v_max_m_s = r.number("v_max_m_s", 0.3, {0.0, 10.0, true});
  const std::string traction =
      "tyre friction carries at most about 1.5 g (15 m/s^2); check the units";
  p.limits.a_max_m_s2 =
      limited_number(r, "a_max_m_s2", 0.5, kPositive, kMaxGroundAccelMS2, traction);
  p.limits.a_lat_max_m_s2 =
      limited_number(r, "a_lat_max_m_s2", 1.0, kPositive, kMaxGroundAccelMS2, traction);
  // 100 rad/s is 16 turns a second: beyond it, most likely degrees per second.
  p.limits.omega_max_rad_s = r.number("omega_max_rad_s", 2.0, {0.0, 100.0, true});
  p.limits.ds_m = r.number("ds_m", 0.001, {0.0, 0.1, true});
  p.wheel_speed_fraction = r.number("wheel_speed_fraction", 0.8, {0.0, 1.0, true});
  p.table_period_s = r.number("table_period_s", 0.001, {0.0, 0.1, true});
  r.finish();
}

/// The keys below `controller` that the registered controllers declare, as a tree: each
/// node a YAML mapping, each leaf a parameter. Children in the order of first declaration
/// (registry order, then each descriptor's), which is the order they are read in.
struct ParameterNode {
  std::string name;
  const control::ControllerParameter* leaf = nullptr;
  std::vector<ParameterNode> children;
};

ParameterNode controller_parameter_tree() {
  ParameterNode root;
  for (const auto& d : control::controllers()) {
    for (const auto& p : d.parameters) {
      ParameterNode* at = &root;
      for (std::size_t begin = 0;;) {
        const std::size_t dot = p.key.find('.', begin);
        const std::string part = p.key.substr(begin, dot == std::string::npos ? dot : dot - begin);
        auto it = std::find_if(at->children.begin(), at->children.end(),
                               [&](const ParameterNode& n) { return n.name == part; });
        if (it == at->children.end()) {
          at->children.push_back({part, nullptr, {}});
          it = std::prev(at->children.end());
        }
        at = &*it;
        if (dot == std::string::npos) {
          break;
        }
        begin = dot + 1;
      }
      if (at->leaf == nullptr) {  // a shared key (controller.sign) is read once
        at->leaf = &p;
      }
    }
  }
  return root;
}

/// Reads the mapping `r` as `node` describes it into `c`, each value defaulting to the one
/// `c` has, and rejects any other key.
void read_parameters(YamlMapReader r, const ParameterNode& node, control::ControllerConfig& c) {
  for (const auto& child : node.children) {
    if (child.leaf == nullptr) {
      read_parameters(r.map(child.name, true), child, c);
      continue;
    }
    const control::ControllerParameter& p = *child.leaf;
    if (p.choices.empty()) {
      c.set(p.key, r.number(child.name, c.value(p.key),
                            {p.range.min, p.range.max, p.range.min_exclusive}));
    } else {
      c.choose(p.key, r.choice(child.name, c.choice(p.key), p.choices));
    }
  }
  r.finish();
}

/// controller: kind, the tracking step's feed-forward lead, and every registered
/// controller's parameters (each controller's descriptor lists its keys: lib/control).
void read_controller(YamlMapReader r, control::ControllerConfig& c, loop::TrackingOptions& t,
                     std::optional<int>& latency_periods, bool& latency_auto) {
  c.kind = r.choice("kind", "variable_pid", control::controller_kinds());
  t.feedforward_lead_s = r.number("feedforward_lead_s", t.feedforward_lead_s, {0.0, 1.0});
  if (r.has("prediction")) {
    YamlMapReader p = r.map("prediction", true);
    if (p.has("latency_periods")) {
      if (p.has("latency_s")) {
        p.fail_here(
            "set either controller.prediction.latency_periods or latency_s, not both: "
            "latency_periods keeps the prediction true at any control rate");
      }
      latency_periods = static_cast<int>(p.integer("latency_periods", 0, 0, 8));
    }
    const YAML::Node latency = p.has("latency_s") ? p.node("latency_s", true) : YAML::Node();
    double seconds = 0.0;
    if (latency.IsScalar() && latency.Scalar() == "auto") {
      latency_auto = true;  // measured by ddmr run; one period until then
      latency_periods = 1;
    } else if (latency.IsScalar() && !YAML::convert<double>::decode(latency, seconds)) {
      p.fail(latency, p.key_path("latency_s"),
             "expected a number of seconds or auto, got '" + echoed(latency.Scalar()) + "'");
    } else {
      t.prediction.latency_s = p.number("latency_s", t.prediction.latency_s, {0.0, 0.5});
    }
    t.prediction.motor_time_constant_s =
        p.number("motor_time_constant_s", t.prediction.motor_time_constant_s, {0.0, 1.0});
    if (t.prediction.enabled() && t.feedforward_lead_s > 0.0) {
      p.fail_here(
          "set either controller.feedforward_lead_s or controller.prediction, not both: each "
          "makes up for the same lag (docs/control.md, 'Latency compensation')");
    }
    p.finish();
  }
  read_parameters(std::move(r), controller_parameter_tree(), c);
}

void read_plant(YamlMapReader r, scenario::Scenario& s) {
  const std::string kind = r.choice("kind", "ideal", {"ideal", "realistic"});
  s.plant = kind == "realistic" ? scenario::PlantKind::kRealistic : scenario::PlantKind::kIdeal;
  auto& p = s.realistic;
  p.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, 1LL << 62));
  p.motor_time_constant_s = r.number("motor_time_constant_s", p.motor_time_constant_s, {0.0, 10.0});
  p.command_latency_steps = static_cast<int>(r.integer("command_latency_steps", 1, 0, 8));
  // An IMU's yaw noise beyond half a turn, or a drift or rate noise beyond a radian per
  // second, is no IMU: most likely degrees written as radians.
  p.imu_yaw_noise_rad = r.number("imu_yaw_noise_rad", p.imu_yaw_noise_rad, {0.0, kPi});
  p.imu_yaw_drift_rad_s = r.number("imu_yaw_drift_rad_s", p.imu_yaw_drift_rad_s, {-1.0, 1.0});
  p.imu_yaw_rate_noise_rad_s =
      r.number("imu_yaw_rate_noise_rad_s", p.imu_yaw_rate_noise_rad_s, {0.0, 1.0});
  p.slip_std = r.number("slip_std", p.slip_std, {0.0, 0.5});
  p.wheel_radius_scale_left = r.number("wheel_radius_scale_left", 1.0, {0.5, 1.5});
  p.wheel_radius_scale_right = r.number("wheel_radius_scale_right", 1.0, {0.5, 1.5});
  p.wheel_separation_scale = r.number("wheel_separation_scale", 1.0, {0.5, 1.5});
  p.integration_step_s =
      r.number("integration_step_s", p.integration_step_s, {kMinIntegrationStepS, 0.01});
  p.push_at_s = r.number("push_at_s", p.push_at_s, {-1.0, 1e6});
  p.push_lateral_m = r.number("push_lateral_m", p.push_lateral_m, {-1.0, 1.0});
  p.push_turn_rad = r.number("push_turn_rad", p.push_turn_rad, {-3.2, 3.2});
  r.finish();
}

/// estimator.filter: the Kalman filter's noises and priors (docs/estimation.md).
void read_pose_filter(YamlMapReader r, estimation::PoseFilterConfig& f) {
  f.wheel_slip_fraction = r.number("wheel_slip_fraction", f.wheel_slip_fraction, {0.0, 0.5, true});
  f.imu_yaw_noise_rad = r.number("imu_yaw_noise_rad", f.imu_yaw_noise_rad, {0.0, 1.0, true});
  f.yaw_drift_prior_rad_s = r.number("yaw_drift_prior_rad_s", f.yaw_drift_prior_rad_s, {0.0, 1.0});
  f.yaw_drift_walk_rad_s_per_sqrt_s =
      r.number("yaw_drift_walk_rad_s_per_sqrt_s", f.yaw_drift_walk_rad_s_per_sqrt_s, {0.0, 1.0});
  f.wheel_asymmetry_prior = r.number("wheel_asymmetry_prior", f.wheel_asymmetry_prior, {0.0, 0.5});
  f.wheel_asymmetry_walk_per_sqrt_m =
      r.number("wheel_asymmetry_walk_per_sqrt_m", f.wheel_asymmetry_walk_per_sqrt_m, {0.0, 0.1});
  f.gyro_rate_noise_rad_s =
      r.number("gyro_rate_noise_rad_s", f.gyro_rate_noise_rad_s, {0.0, 1.0, true});
  r.finish();
}

/// estimator.health: the innovation checks (docs/estimation.md, "Estimate health").
void read_estimate_health(YamlMapReader r, estimation::InnovationMonitorConfig& h) {
  h.window_s = r.number("window_s", h.window_s, {0.0, 60.0, true});
  h.slip_degraded_ratio = r.number("slip_degraded_ratio", h.slip_degraded_ratio, {1.0, 100.0});
  h.yaw_gate_nis = r.number("yaw_gate_nis", h.yaw_gate_nis, {1.0, 1e6});
  h.push_lateral_std_m = r.number("push_lateral_std_m", h.push_lateral_std_m, {0.0, 10.0});
  h.imu_missing_s = r.number("imu_missing_s", h.imu_missing_s, {0.0, 60.0});
  h.recover_s = r.number("recover_s", h.recover_s, {0.0, 600.0});
  h.lost_position_m = r.number("lost_position_m", h.lost_position_m, {0.0, 1e3, true});
  h.lost_slip_ratio = r.number("lost_slip_ratio", h.lost_slip_ratio, {1.0, 100.0});
  h.lost_after_s = r.number("lost_after_s", h.lost_after_s, {0.0, 600.0});
  r.finish();
}

void read_estimator(YamlMapReader r, scenario::Scenario& s) {
  const std::string kind = r.choice("kind", "complementary", {"complementary", "filter"});
  s.estimator.kind = kind == "filter" ? estimation::EstimatorConfig::Kind::kFilter
                                      : estimation::EstimatorConfig::Kind::kComplementary;
  s.estimator.yaw_fusion_time_constant_s =
      r.number("yaw_fusion_time_constant_s", s.estimator.yaw_fusion_time_constant_s, {-1.0, 1e6});
  if (r.has("filter")) {
    read_pose_filter(r.map("filter", true), s.estimator.filter);
  }
  if (r.has("health")) {
    read_estimate_health(r.map("health", true), s.estimator.health);
  }
  s.estimator.rest_s = r.number("rest_s", s.estimator.rest_s, {0.0, 60.0});
  const std::string source = r.choice("state_source", "auto", {"auto", "ground_truth", "odometry"});
  s.sim.state_source = source == "ground_truth" ? scenario::StateSource::kGroundTruth
                       : source == "odometry"   ? scenario::StateSource::kOdometry
                                                : scenario::StateSource::kAuto;
  r.finish();
}

/// The control rate was once sim.rate_hz and run.rate_hz: say where it went.
void reject_moved_rate(YamlMapReader& r) {
  if (r.has("rate_hz")) {
    r.fail(r.node("rate_hz", true), r.key_path("rate_hz"),
           "moved: the control rate is the top-level key control_rate_hz, one for ddmr sim and "
           "ddmr run alike");
  }
}

void read_sim(YamlMapReader r, scenario::SimConfig& s) {
  reject_moved_rate(r);
  s.settle_s = r.number("settle_s", s.settle_s, {0.0, 3600.0});
  YamlMapReader o = r.map("initial_offset", true);
  s.initial_offset.x_m = o.number("x_m", 0.0, {-100.0, 100.0});
  s.initial_offset.y_m = o.number("y_m", 0.0, {-100.0, 100.0});
  s.initial_offset.theta_rad = o.number("theta_deg", 0.0, {-180.0, 180.0}) * kDegToRad;
  o.finish();
  r.finish();
}

bool read_bool(YamlMapReader& r, const std::string& key, bool fallback) {
  const YAML::Node n = r.node(key, true);
  if (!n.IsDefined()) {
    return fallback;
  }
  bool value = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, value)) {
    r.fail(n, r.key_path(key), "expected true or false");
  }
  return value;
}

void read_run(YamlMapReader r, scenario::RunConfig& c) {
  reject_moved_rate(r);
  c.cycle = r.choice("cycle", "timer", {"timer", "sensor"}) == "sensor"
                ? scenario::RunConfig::Cycle::kSensor
                : scenario::RunConfig::Cycle::kTimer;
  c.control_priority = static_cast<int>(r.integer("control_priority", c.control_priority, 1, 99));
  c.control_cpu = static_cast<int>(r.integer("control_cpu", c.control_cpu, -1, 1023));
  c.require_rt = read_bool(r, "require_rt", c.require_rt);
  c.lock_memory = read_bool(r, "lock_memory", c.lock_memory);
  c.hold_cpu_dma_latency = read_bool(r, "hold_cpu_dma_latency", c.hold_cpu_dma_latency);
  c.link_timeout_s = r.number("link_timeout_s", c.link_timeout_s, {0.0, 60.0, true});
  c.max_outage_s = r.number("max_outage_s", c.max_outage_s, {0.0, 3600.0});
  c.link_degraded_s = r.number("link_degraded_s", c.link_degraded_s, {0.0, 60.0, true});
  // At least a tenth of a second: the first frame comes a report period and the link's
  // latency after the start at best (a board's, after its HELLO); less is a run that can
  // only fault at its start.
  c.start_timeout_s = r.number("start_timeout_s", c.start_timeout_s, {0.1, 600.0});
  c.settle_s = r.number("settle_s", c.settle_s, {0.0, 60.0});
  c.status_period_s = r.number("status_period_s", c.status_period_s, {0.05, 3600.0});
  c.telemetry_queue = static_cast<std::size_t>(
      r.integer("telemetry_queue", static_cast<long long>(c.telemetry_queue), 16, 1 << 20));
  c.operator_heartbeat_s = r.number("operator_heartbeat_s", c.operator_heartbeat_s, {0.0, 60.0});
  if (c.operator_heartbeat_s > 0.0 && c.operator_heartbeat_s < kMinOperatorHeartbeatS) {
    r.fail(r.node("operator_heartbeat_s", true), r.key_path("operator_heartbeat_s"),
           "value " + str(c.operator_heartbeat_s) +
               " s is shorter than any operator's heartbeats come (they cross DDS from a "
               "person's or a script's loop): the robot would only hold; at least 0.1 s, or 0 "
               "for no deadman");
  }
  c.unsecured_commands = r.choice("unsecured_commands", "stop_only", {"stop_only", "all"}) == "all"
                             ? scenario::RunConfig::UnsecuredCommands::kAll
                             : scenario::RunConfig::UnsecuredCommands::kStopOnly;
  r.finish();
}

void read_hal(YamlMapReader r, scenario::HalConfig& c) {
  // The names are the schema's list, the one the runtime's backend registry is checked
  // against at compile time.
  const std::vector<std::string> backends(scenario::HalConfig::kBackends.begin(),
                                          scenario::HalConfig::kBackends.end());
  c.backend = r.choice("backend", std::string(scenario::HalConfig::kSimulated), backends);
  const bool serial = c.backend == scenario::HalConfig::kSerial;
  {
    YamlMapReader s = r.map("simulated", true);
    c.report_rate_hz = s.number("report_rate_hz", c.report_rate_hz, {1.0, 10000.0});
    c.link_latency_s = s.number("link_latency_s", c.link_latency_s, {0.0, 1.0});
    s.finish();
  }
  {
    YamlMapReader s = r.map("serial", !serial);
    if (serial || s.has("device")) {
      const YAML::Node n = s.node("device", !serial);
      if (n.IsDefined()) {
        if (!n.IsScalar() || n.Scalar().empty()) {
          s.fail(n, s.key_path("device"), "expected the path of the serial port");
        }
        c.device = n.Scalar();
      }
    }
    const long long baud = s.integer("baud", c.baud, 9600, 4000000);
    if (baud != 9600 && baud != 19200 && baud != 38400 && baud != 57600 && baud != 115200 &&
        baud != 230400 && baud != 460800 && baud != 500000 && baud != 921600 && baud != 1000000 &&
        baud != 2000000 && baud != 4000000) {
      s.fail(s.node("baud", true), s.key_path("baud"),
             "unsupported baud rate " + std::to_string(baud));
    }
    c.baud = static_cast<int>(baud);
    c.hello_timeout_s = s.number("hello_timeout_s", c.hello_timeout_s, {0.1, 60.0});
    // Whole hertz up to 1 kHz: the firmware reports every kReportPeriodMs milliseconds and
    // its HELLO carries the rate as an integer.
    c.serial_report_rate_hz =
        static_cast<int>(s.integer("report_rate_hz", c.serial_report_rate_hz, 1, 1000));
    s.finish();
  }
  r.finish();
}

std::string read_string(YamlMapReader& r, const std::string& key, const std::string& fallback) {
  const YAML::Node n = r.node(key, true);
  if (!n.IsDefined()) {
    return fallback;
  }
  if (!n.IsScalar()) {
    r.fail(n, r.key_path(key), "expected a string");
  }
  return n.Scalar();
}

void read_telemetry(YamlMapReader r, scenario::TelemetryConfig& c, const std::string& source) {
  c.dds = read_bool(r, "dds", c.dds);
  c.domain_id = static_cast<int>(r.integer("domain_id", c.domain_id, 0, 232));
  c.robot_id = read_string(r, "robot_id", c.robot_id);
  if (const std::string why = scenario::robot_id_problem(c.robot_id); !why.empty()) {
    r.fail(r.node("robot_id", true), r.key_path("robot_id"), why);
  }
  // At least one state every 10 s: a monitor shows the robot as gone after a few seconds.
  c.state_rate_hz = r.number("state_rate_hz", c.state_rate_hz, {0.1, 1000.0});
  c.profile_file = read_string(r, "profile_file", c.profile_file);
  if (!c.profile_file.empty() && c.profile_file[0] != '/') {
    const auto slash = source.rfind('/');
    if (slash != std::string::npos) {
      c.profile_file = source.substr(0, slash + 1) + c.profile_file;
    }
  }
  c.ros2_compat = read_bool(r, "ros2_compat", c.ros2_compat);
  c.discovery_server = read_string(r, "discovery_server", c.discovery_server);
  if (r.has("discovery_server") && c.discovery_server.empty()) {
    r.fail(r.node("discovery_server", true), r.key_path("discovery_server"),
           "empty: give IPV4:PORT, or remove the key for simple discovery");
  }
  if (!c.discovery_server.empty()) {
    std::string why;
    if (!scenario::parse_discovery_server(c.discovery_server, why)) {
      r.fail(r.node("discovery_server", true), r.key_path("discovery_server"), why);
    }
    if (r.has("security")) {
      r.fail(r.node("discovery_server", true), r.key_path("discovery_server"),
             "Fast DDS 2.9's Discovery Server cannot be combined with DDS Security "
             "(telemetry.security): use one or the other (docs/security.md)");
    }
  }
  c.duplicate_robot_id_written = r.has("duplicate_robot_id");
  c.warn_on_duplicate_robot_id =
      r.choice("duplicate_robot_id", std::string(r.has("robot_id") ? "refuse" : "warn"),
               {"refuse", "warn"}) == "warn";
  if (r.has("security")) {
    YamlMapReader s = r.map("security", false);
    c.keystore = read_string(s, "keystore", "");
    c.enclave = read_string(s, "enclave", "");
    s.finish();  // first: a misspelt keystore is named as the unknown key it is
    if (c.keystore.empty()) {
      s.fail(r.node("security", false), s.key_path("keystore"),
             "required: the keystore made by `ddmr keys create`");
    }
    if (c.keystore[0] != '/') {
      const auto slash = source.rfind('/');
      if (slash != std::string::npos) {
        c.keystore = source.substr(0, slash + 1) + c.keystore;
      }
    }
    try {
      security::check_enclave_name(c.enclave);
    } catch (const std::invalid_argument& e) {
      s.fail(s.node("enclave", true), s.key_path("enclave"), e.what());
    }
  }
  r.finish();
}

/// The value node at `path` (section, key or section, subsection, key) below `at` when the
/// file wrote it; an undefined node otherwise. Reads through const nodes, which never add keys.
YAML::Node written(const YAML::Node& at, const std::vector<std::string>& path, std::size_t i = 0) {
  if (i == path.size()) {
    return at;
  }
  if (!at.IsDefined() || !at.IsMap()) {
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return written(at[path[i]], path, i + 1);
}

using KeyPath = std::vector<std::string>;

std::string dotted(const KeyPath& path) {
  std::string key;
  for (const auto& part : path) {
    key += (key.empty() ? "" : ".") + part;
  }
  return key;
}

/// The first of `blame` that the file wrote, or none.
std::optional<KeyPath> first_written(const YAML::Node& root, const std::vector<KeyPath>& blame) {
  for (const auto& path : blame) {
    if (written(root, path).IsDefined()) {
      return path;
    }
  }
  return std::nullopt;
}

/// A rule between keys broken: reported at the first of `blame` that the file wrote, or at
/// the file when it wrote none of them.
[[noreturn]] void fail_at_written(const YAML::Node& root, const std::string& file,
                                  const std::vector<KeyPath>& blame, const std::string& why) {
  if (const std::optional<KeyPath> path = first_written(root, blame)) {
    throw ConfigError(located(file, written(root, *path), dotted(*path), why));
  }
  throw ConfigError(file + ": " + why);
}

/// controller.prediction.latency_periods at the control rate: within latency_s's 0.5 s.
void check_prediction_horizon(const YAML::Node& root, const scenario::Scenario& s,
                              const std::string& file) {
  if (s.prediction_latency_periods && s.tracking.prediction.latency_s > 0.5) {
    fail_at_written(root, file,
                    {{"controller", "prediction", "latency_periods"}, {"control_rate_hz"}},
                    "controller.prediction.latency_periods " + str(*s.prediction_latency_periods) +
                        " at " + str(s.control_rate_hz) + " Hz would predict " +
                        str(s.tracking.prediction.latency_s) + " s ahead; at most 0.5 s");
  }
}

/// The rules between the link timing keys (docs/config.md, "Link timing"). Checked after
/// every section is read; a broken rule is reported at the first of `blame` that the file
/// wrote (the defaults obey every rule, so one of them was written).
void check_link_timing(const YAML::Node& root, const scenario::Scenario& s,
                       const std::string& file) {
  const auto fail = [&](const std::vector<KeyPath>& blame, const std::string& why) {
    fail_at_written(root, file, blame, why);
  };
  const scenario::RunConfig& run = s.run;
  const std::vector<std::string> timeout{"run", "link_timeout_s"};
  const std::vector<std::string> degraded{"run", "link_degraded_s"};
  if (!(run.link_degraded_s < run.link_timeout_s)) {
    fail({degraded, timeout}, "run.link_degraded_s (" + str(run.link_degraded_s) +
                                  " s) must be below run.link_timeout_s (" +
                                  str(run.link_timeout_s) +
                                  " s): the link would be lost before it is ever degraded");
  }
  // Only the selected backend's section is used, so only its timing is checked.
  const bool serial = s.hal.backend == scenario::HalConfig::kSerial;
  const double rate_hz = serial ? s.hal.serial_report_rate_hz : s.hal.report_rate_hz;
  const std::vector<std::string> rate{"hal", serial ? "serial" : "simulated", "report_rate_hz"};
  // The host judges the link by the age of the newest report: reports further apart than
  // the degraded threshold would flag it degraded between every two.
  if (!(1.0 / rate_hz < run.link_degraded_s)) {
    fail({rate, degraded}, "a report every " + str(1.0 / rate_hz) + " s (" + str(rate_hz) +
                               " Hz) must be more often than run.link_degraded_s (" +
                               str(run.link_degraded_s) +
                               " s): the link would look degraded between every two reports");
  }
  // The sensor-released cycle runs at the report rate: control_rate_hz, which the gains and
  // filters are tuned for, must say the same (the run would otherwise run at another rate).
  if (run.cycle == scenario::RunConfig::Cycle::kSensor &&
      std::abs(rate_hz - s.control_rate_hz) > 1e-9 * rate_hz) {
    fail({{"run", "cycle"}, {"control_rate_hz"}, rate},
         "control_rate_hz (" + str(s.control_rate_hz) + " Hz) must equal hal." +
             (serial ? "serial" : "simulated") + ".report_rate_hz (" + str(rate_hz) +
             " Hz) with run.cycle: sensor: each report releases one control cycle");
  }
  // One way: every sensor report the host holds is at least this old, and a command computed
  // from a report older than run.link_degraded_s is zero (docs/protocol.md, "Report age on the
  // board's clock"): at or above it the robot would never move.
  if (!serial && !(s.hal.link_latency_s < run.link_degraded_s)) {
    fail({{"hal", "simulated", "link_latency_s"}, degraded},
         "the one-way hal.simulated.link_latency_s (" + str(s.hal.link_latency_s) +
             " s) must be below run.link_degraded_s (" + str(run.link_degraded_s) +
             " s): every report would arrive too old for a non-zero command, and the robot "
             "would never move");
  }
}

/// The deadman counts only heartbeats the robot takes: on an unsecured domain (no
/// telemetry.security) with run.unsecured_commands: stop_only it takes none, so a run with
/// run.operator_heartbeat_s would never start. Refused at the deadman's key.
void check_operator_commands(const YAML::Node& root, const scenario::Scenario& s,
                             const std::string& file) {
  if (s.run.operator_heartbeat_s > 0.0 && s.telemetry.keystore.empty() &&
      s.run.unsecured_commands == scenario::RunConfig::UnsecuredCommands::kStopOnly) {
    throw ConfigError(
        located(file, written(root, {"run", "operator_heartbeat_s"}), "run.operator_heartbeat_s",
                "the deadman would wait for ever: on an unsecured domain run.unsecured_commands: "
                "stop_only (the default) ignores every heartbeat; set telemetry.security, or "
                "run.unsecured_commands: all (docs/security.md)"));
  }
}

/// The work the reference asks of the machine (ddmr/trajectory/work_bounds.hpp), from the
/// curve's true length: refused at the key that sized it, with the bound, before a command
/// would run for hours or run out of memory. The builders check the same again (for the
/// command line's overrides).
void check_work_bounds(const YAML::Node& root, const scenario::Scenario& s,
                       const std::string& file) {
  const bool paper = s.profile.kind == scenario::ProfileConfig::Kind::kPaper;
  const double v_max = s.profile.limits.v_max_m_s;
  double length_m = 0.0;
  double duration_s = 0.0;  // exact for the paper profile, a lower bound for the limited one
  try {
    std::vector<std::string> warnings;  // the commands build the curve again and print them
    const trajectory::NurbsCurve curve = scenario::build_curve(s.trajectory, warnings);
    length_m = trajectory::ArcLength(curve).total_m();
    duration_s =
        paper ? trajectory::max_parametric_speed(curve) * (curve.u_max() - curve.u_min()) / v_max
              : length_m / v_max;
  } catch (const trajectory::CurveError&) {
    return;  // the commands build the curve again and say why it cannot be
  }
  const KeyPath ds{"profile", "ds_m"};
  const KeyPath points{"trajectory", "points"};
  if (!paper) {  // the arc-length grid is the limited profile's
    const double least = std::max(trajectory::kMinDsM, length_m / trajectory::kMaxArcGridPoints);
    if (s.profile.limits.ds_m < least) {
      const bool at_ds = first_written(root, {ds, points}) == ds;
      fail_at_written(root, file, {ds, points},
                      (at_ds ? "" : "profile.ds_m ") + str(s.profile.limits.ds_m) + " would need " +
                          str(length_m / s.profile.limits.ds_m) + " grid points along the " +
                          str(length_m) + " m path; at least " + str(least));
    }
  }
  const KeyPath period{"profile", "table_period_s"};
  const KeyPath speed{"profile", "v_max_m_s"};
  const double least =
      std::max(trajectory::kMinTablePeriodS, duration_s / trajectory::kMaxTableSamples);
  if (s.profile.table_period_s < least) {
    const double samples = duration_s / s.profile.table_period_s;
    const std::string run = str(samples) + " table samples (a run of " +
                            (paper ? "" : "at least ") + str(duration_s) + " s at " + str(v_max) +
                            " m/s along " + str(length_m) + " m)";
    const bool at_period = first_written(root, {period, speed, points}) == period;
    if (at_period && least <= 0.1) {
      fail_at_written(
          root, file, {period},
          str(s.profile.table_period_s) + " would need " + run + "; at least " + str(least));
    }
    fail_at_written(
        root, file, {period, speed, points},
        "the reference table would need " + run + ", one every " + str(s.profile.table_period_s) +
            " s; at most " + str(trajectory::kMaxTableSamples) + ": raise profile.v_max_m_s" +
            (least <= 0.1 ? " or profile.table_period_s (at least " + str(least) + ")" : ""));
  }
}

/// A robot state is published from the control loop, at most once a cycle: a written
/// telemetry.state_rate_hz above control_rate_hz would not be the rate the robot publishes.
void check_state_rate(const YAML::Node& root, const scenario::Scenario& s,
                      const std::string& file) {
  // Only a written rate: the default (50 Hz) is a most, taken down to a slower loop's rate.
  const KeyPath state{"telemetry", "state_rate_hz"};
  if (s.telemetry.state_rate_hz > s.control_rate_hz && first_written(root, {state})) {
    fail_at_written(root, file, {state},
                    str(s.telemetry.state_rate_hz) + " Hz is above control_rate_hz (" +
                        str(s.control_rate_hz) +
                        " Hz): a state is published at most once a control cycle; at most " +
                        str(s.control_rate_hz));
  }
}

}  // namespace

scenario::Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    // Every document, not YAML::Load's first only: a second one would be ignored silently.
    const std::vector<YAML::Node> documents = YAML::LoadAll(yaml_text);
    if (!documents.empty()) {
      root = documents.front();
    }
    for (std::size_t i = 1; i < documents.size(); ++i) {
      if (documents[i].IsDefined() && !documents[i].IsNull()) {
        throw ConfigError(located(source_name, documents[i],
                                  "(document " + std::to_string(i + 1) + ")",
                                  "a second YAML document: a config is one document (remove the "
                                  "'---' and what follows it, or merge the two)"));
      }
    }
  } catch (const YAML::Exception& e) {
    std::ostringstream out;
    out << source_name << ':' << e.mark.line + 1 << ':' << e.mark.column + 1
        << ": YAML syntax error: " << e.msg;
    throw ConfigError(out.str());
  }
  scenario::Scenario s;
  s.source = source_name;
  try {
    if (!root.IsDefined() || root.IsNull()) {
      throw ConfigError(source_name + ": the file is empty");
    }
    YamlMapReader top(root, "", source_name);
    s.control_rate_hz = top.number("control_rate_hz", s.control_rate_hz, {1.0, 100000.0});
    read_robot(top.map("robot", false), s.robot);
    read_trajectory(top.map("trajectory", false), s.trajectory);
    read_profile(top.map("profile", true), s.profile);
    read_controller(top.map("controller", true), s.controller, s.tracking,
                    s.prediction_latency_periods, s.prediction_latency_auto);
    s.set_control_rate_hz(s.control_rate_hz);  // latency_periods into seconds
    check_prediction_horizon(root, s, source_name);
    read_plant(top.map("plant", true), s);
    read_estimator(top.map("estimator", true), s);
    read_sim(top.map("sim", true), s.sim);
    read_run(top.map("run", true), s.run);
    read_hal(top.map("hal", true), s.hal);
    read_telemetry(top.map("telemetry", true), s.telemetry, source_name);
    top.finish();
    check_link_timing(root, s, source_name);
    check_operator_commands(root, s, source_name);
    check_state_rate(root, s, source_name);
    check_work_bounds(root, s, source_name);
  } catch (const YAML::Exception& e) {
    std::ostringstream out;
    out << source_name << ':' << e.mark.line + 1 << ':' << e.mark.column + 1 << ": " << e.msg;
    throw ConfigError(out.str());
  }
  return s;
}

scenario::Scenario load_scenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(path + ": cannot open config file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw ConfigError(path + ": cannot read config file: " + std::strerror(errno));
  }
  return parse_scenario(text.str(), path);
}

}  // namespace ddmr::config
