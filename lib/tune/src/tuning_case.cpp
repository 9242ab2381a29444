#include "ddmr/tune/tuning_case.hpp"

#include <numbers>

namespace ddmr::tune {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TuningCase nominal_of(const scenario::Scenario& base, std::string name, std::uint64_t seed) {
  TuningCase c;
  c.name = std::move(name);
  c.seed = seed;
  c.motor_time_constant_s = base.realistic.motor_time_constant_s;
  c.command_latency_steps = base.realistic.command_latency_steps;
  c.rate_hz = base.control_rate_hz;
  c.slip_std = base.realistic.slip_std;
  return c;
}

}  // namespace

scenario::Scenario apply_case(const scenario::Scenario& base, const TuningCase& c) {
  scenario::Scenario s = base;
  s.plant = scenario::PlantKind::kRealistic;
  s.realistic.seed = c.seed;
  s.realistic.motor_time_constant_s = c.motor_time_constant_s;
  s.realistic.command_latency_steps = c.command_latency_steps;
  s.realistic.wheel_radius_scale_left =
      base.realistic.wheel_radius_scale_left * c.wheel_radius_scale_left;
  s.realistic.wheel_radius_scale_right =
      base.realistic.wheel_radius_scale_right * c.wheel_radius_scale_right;
  s.realistic.slip_std = c.slip_std;
  s.realistic.imu_yaw_drift_rad_s = base.realistic.imu_yaw_drift_rad_s * c.imu_drift_scale;
  s.control_rate_hz = c.rate_hz;
  s.tracking.prediction.latency_s *= base.control_rate_hz / c.rate_hz;
  s.sim.initial_offset = c.start_offset;
  s.realistic.push_at_s = c.push_at_s;
  s.realistic.push_lateral_m = c.push_lateral_m;
  s.realistic.push_turn_rad = c.push_turn_rad;
  if (c.true_state) {
    s.sim.state_source = scenario::StateSource::kGroundTruth;
  }
  return s;
}

std::vector<TuningCase> robust_case_set(const scenario::Scenario& base, std::uint64_t first_seed) {
  std::vector<TuningCase> set;
  std::uint64_t seed = first_seed;
  auto add = [&](std::string name, auto&& change) {
    TuningCase c = nominal_of(base, std::move(name), seed++);
    change(c);
    set.push_back(c);
  };
  add("nominal", [](TuningCase&) {});
  add("motor lag 30 ms", [](TuningCase& c) { c.motor_time_constant_s = 0.03; });
  add("motor lag 80 ms", [](TuningCase& c) { c.motor_time_constant_s = 0.08; });
  add("motor lag 120 ms", [](TuningCase& c) { c.motor_time_constant_s = 0.12; });
  add("latency 0 periods", [](TuningCase& c) { c.command_latency_steps = 0; });
  add("latency 2 periods", [](TuningCase& c) { c.command_latency_steps = 2; });
  add("50 Hz", [](TuningCase& c) { c.rate_hz = 50.0; });
  add("200 Hz", [](TuningCase& c) { c.rate_hz = 200.0; });
  add("start 0.1 m left, +10 deg", [](TuningCase& c) { c.start_offset = {0.0, 0.1, 10 * kDeg}; });
  add("start 0.07 m back and right, -10 deg", [](TuningCase& c) {
    c.start_offset = {-0.07, -0.07, -10 * kDeg};
  });
  add("left wheel +1 %", [](TuningCase& c) { c.wheel_radius_scale_left = 1.01; });
  add("left -1 %, right +1 %", [](TuningCase& c) {
    c.wheel_radius_scale_left = 0.99;
    c.wheel_radius_scale_right = 1.01;
  });
  add("slip noise 2 %", [](TuningCase& c) { c.slip_std = 0.02; });
  add("IMU drift x3", [](TuningCase& c) { c.imu_drift_scale = 3.0; });
  add("lag 120 ms, latency 2, 50 Hz", [](TuningCase& c) {
    c.motor_time_constant_s = 0.12;
    c.command_latency_steps = 2;
    c.rate_hz = 50.0;
  });
  add("lag 30 ms, latency 0, 200 Hz, start off", [](TuningCase& c) {
    c.motor_time_constant_s = 0.03;
    c.command_latency_steps = 0;
    c.rate_hz = 200.0;
    c.start_offset = {0.05, -0.05, 5 * kDeg};
  });
  return set;
}

std::vector<TuningCase> disturbed_case_set(const scenario::Scenario& base,
                                           std::uint64_t first_seed) {
  std::vector<TuningCase> set;
  std::uint64_t seed = first_seed;
  auto add = [&](std::string name, auto&& change) {
    TuningCase c = nominal_of(base, std::move(name), seed++);
    c.true_state = true;
    change(c);
    set.push_back(c);
  };
  add("undisturbed", [](TuningCase&) {});
  add("start 0.1 m left, +10 deg", [](TuningCase& c) { c.start_offset = {0.0, 0.1, 10 * kDeg}; });
  add("start 0.2 m right, -20 deg", [](TuningCase& c) {
    c.start_offset = {0.0, -0.2, -20 * kDeg};
  });
  add("start 0.3 m back and left, +30 deg", [](TuningCase& c) {
    c.start_offset = {-0.21, 0.21, 30 * kDeg};
  });
  add("push 0.1 m left at 8 s", [](TuningCase& c) {
    c.push_at_s = 8.0;
    c.push_lateral_m = 0.1;
  });
  add("push 0.2 m right at 14 s", [](TuningCase& c) {
    c.push_at_s = 14.0;
    c.push_lateral_m = -0.2;
  });
  add("push 0.1 m left and 20 deg at 20 s", [](TuningCase& c) {
    c.push_at_s = 20.0;
    c.push_lateral_m = 0.1;
    c.push_turn_rad = 20 * kDeg;
  });
  add("start 0.1 m off, push 0.1 m at 14 s", [](TuningCase& c) {
    c.start_offset = {0.0, -0.1, 0.0};
    c.push_at_s = 14.0;
    c.push_lateral_m = 0.1;
  });
  return set;
}

std::vector<TuningCase> nominal_case_set(const scenario::Scenario& base, std::uint64_t first_seed) {
  const double tau = base.realistic.motor_time_constant_s;
  struct Row {
    const char* name;
    double tau_scale, radius_scale, drift_scale;
  };
  const Row rows[] = {{"nominal", 1.0, 1.0, 1.0},
                      {"motor lag +30 %", 1.3, 1.0, 1.0},
                      {"motor lag -30 %", 0.7, 1.0, 1.0},
                      {"radius +2 %, IMU drift x3", 1.0, 1.02, 3.0},
                      {"radius -2 %, IMU drift reversed", 1.0, 0.98, -1.0},
                      {"lag +30 %, radius -2 %, drift x-3", 1.3, 0.98, -3.0}};
  std::vector<TuningCase> set;
  std::uint64_t seed = first_seed;
  for (const Row& r : rows) {
    TuningCase c = nominal_of(base, r.name, seed++);
    c.motor_time_constant_s = tau * r.tau_scale;
    c.wheel_radius_scale_left = r.radius_scale;
    c.wheel_radius_scale_right = r.radius_scale;
    c.imu_drift_scale = r.drift_scale;
    set.push_back(c);
  }
  return set;
}

}  // namespace ddmr::tune
