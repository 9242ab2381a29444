// Controller step (reference lookup + scheduled PID + inverse kinematics), the pose filter's
// update and NURBS evaluation, with Google Benchmark. Each benchmark also reports its heap
// allocations per iteration (counted by tests/support/rt_probe.cpp): the target is 0.

#include <benchmark/benchmark.h>

#include <random>

#include "../tests/support/rt_probe.hpp"
#include "ddmr/config/scenario_loader.hpp"
#include "ddmr/control/variable_pid_controller.hpp"
#include "ddmr/estimation/odometry_estimator.hpp"
#include "ddmr/loop/tracking_step.hpp"
#include "ddmr/scenario/scenario_builder.hpp"
#include "ddmr/trajectory/closest_point.hpp"

namespace {

struct Fixture {
  ddmr::scenario::Scenario scenario =
      ddmr::config::load_scenario(DDMR_SOURCE_DIR "/config/sim.yaml");
  std::vector<std::string> warnings;
  ddmr::trajectory::NurbsCurve curve = ddmr::scenario::build_curve(scenario.trajectory, warnings);
  ddmr::trajectory::ReferenceTable reference =
      ddmr::scenario::build_reference(curve, scenario.profile, scenario.robot);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void report_allocations(benchmark::State& state, const ddmr::test::RtProbeCounts& before) {
  const auto after = ddmr::test::rt_probe_counts();
  state.counters["allocs_per_iter"] =
      benchmark::Counter(static_cast<double>(after.allocations - before.allocations) /
                         static_cast<double>(state.iterations()));
}

void BM_ControllerStep(benchmark::State& state) {
  Fixture& f = fixture();
  ddmr::control::VariablePidController controller(
      ddmr::control::variable_pid_config(f.scenario.controller));
  ddmr::estimation::OdometryEstimator estimator(f.scenario.robot, f.scenario.estimator);
  ddmr::loop::TrackingStep step(
      f.reference, controller, estimator,
      {f.scenario.robot.geometry, f.scenario.robot.wheel_speed_max_rad_s});
  ddmr::estimation::EstimatorInput in{0.0, 0, 0, 0.0, true};
  step.start({0, 0, 0}, in);
  double t = 0.0;
  const auto before = ddmr::test::rt_probe_counts();
  for (auto _ : state) {
    t += 0.01;
    if (t > f.reference.duration_s())
      t = 0.0;
    in.t_s = t;
    in.left_counts += 37;
    in.right_counts += 41;
    auto r = step.step(t, 0.01, in);
    benchmark::DoNotOptimize(r);
  }
  report_allocations(state, before);
}
BENCHMARK(BM_ControllerStep);

// One period of the pose filter (estimator.kind: filter): the prediction from the count
// increments, the gyro's turn, the IMU yaw, the innovation checks (issue 26: goal <= 2 us,
// 0 allocations).
void BM_FilterUpdate(benchmark::State& state) {
  Fixture& f = fixture();
  ddmr::estimation::EstimatorConfig config = f.scenario.estimator;
  config.kind = ddmr::estimation::EstimatorConfig::Kind::kFilter;
  ddmr::estimation::OdometryEstimator estimator(f.scenario.robot, config);
  ddmr::estimation::EstimatorInput in{0.0, 0, 0, 0.0, true, 0.0};
  estimator.reset({0, 0, 0}, in);
  const auto before = ddmr::test::rt_probe_counts();
  for (auto _ : state) {
    in.t_s += 0.01;
    in.left_counts += 37;
    in.right_counts += 41;
    in.imu_yaw_rate_rad_s = 0.0475 * (41.0 - 37.0) * 2.0 * 3.14159 / 28000.0 / 0.3 / 0.01;
    in.imu_yaw_rad += in.imu_yaw_rate_rad_s * 0.01;
    benchmark::DoNotOptimize(estimator.update(in));
  }
  report_allocations(state, before);
}
BENCHMARK(BM_FilterUpdate);

void BM_ReferenceLookup(benchmark::State& state) {
  Fixture& f = fixture();
  double t = 0.0;
  for (auto _ : state) {
    t += 0.0037;
    if (t > f.reference.duration_s())
      t = 0.0;
    benchmark::DoNotOptimize(f.reference.sample(t));
  }
}
BENCHMARK(BM_ReferenceLookup);

void BM_NurbsDerivatives(benchmark::State& state) {
  Fixture& f = fixture();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> us(4096);
  for (auto& x : us)
    x = u(rng);
  std::size_t i = 0;
  const auto before = ddmr::test::rt_probe_counts();
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.curve.derivatives(us[i++ & 4095], 3));
  }
  report_allocations(state, before);
}
BENCHMARK(BM_NurbsDerivatives);

void BM_NurbsPoint(benchmark::State& state) {
  Fixture& f = fixture();
  double u = 0.0;
  for (auto _ : state) {
    u += 0.000123;
    if (u > 1.0)
      u = 0.0;
    benchmark::DoNotOptimize(f.curve.point(u));
  }
}
BENCHMARK(BM_NurbsPoint);

void BM_ClosestPointWindow(benchmark::State& state) {
  Fixture& f = fixture();
  double u = 0.0;
  for (auto _ : state) {
    u += 0.001;
    if (u > 1.0)
      u = 0.0;
    const Eigen::Vector2d p = f.curve.point(u) + Eigen::Vector2d(0.01, -0.01);
    benchmark::DoNotOptimize(
        ddmr::trajectory::closest_point(f.curve, p, u - 0.05, u + 0.05, 24, u));
  }
}
BENCHMARK(BM_ClosestPointWindow);

}  // namespace

BENCHMARK_MAIN();
