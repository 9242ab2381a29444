#include "calibrate_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ddmr/calibration/geometry_fit.hpp"
#include "ddmr/calibration/simulated_calibration.hpp"
#include "ddmr/calibration/true_geometry.hpp"
#include "ddmr/config/edited_config.hpp"
#include "exit_codes.hpp"
#include "scenario_overrides.hpp"

namespace ddmr::app {
namespace {

struct CalibrateOptions {
  ScenarioOverrides scenario;
  std::string out_path;
  calibration::ProcedureConfig procedure;
  calibration::TapeMeasureConfig tape;
};

/// The command line that wrote a config, for its header.
std::string command_line(const CalibrateOptions& opt) {
  std::ostringstream c;
  c << "ddmr calibrate --config " << opt.scenario.config_path;
  if (!opt.scenario.plant.empty()) {
    c << " --plant " << opt.scenario.plant;
  }
  if (opt.scenario.seed >= 0) {
    c << " --seed " << opt.scenario.seed;
  }
  if (opt.scenario.rate_hz > 0.0) {
    c << " --rate-hz " << opt.scenario.rate_hz;
  }
  c << " --repeats " << opt.procedure.repeats << " --straight-m " << opt.procedure.straight_m
    << " --spin-turns " << opt.procedure.spin_turns << " --tape-sigma-m " << opt.tape.sigma_m;
  return c.str();
}

std::string result_table(const scenario::Scenario& s, const calibration::GeometryEstimate& e,
                         const kinematics::DiffDriveGeometry& truth, double true_drift_rad_s) {
  using P = calibration::GeometryEstimate;
  std::ostringstream t;
  t << "| quantity | as built | estimated | +- 1 sigma | truth (simulated) | estimated - truth "
       "| in sigmas |\n|---|---:|---:|---:|---:|---:|---:|\n";
  char line[256];
  const auto row = [&](const char* name, double built, double value, double sigma, double true_v,
                       double unit, int decimals) {
    std::snprintf(line, sizeof line, "| %s | %.*f | %.*f | %.*f | %.*f | %+.*f | %+.1f |\n", name,
                  decimals, built * unit, decimals, value * unit, decimals, sigma * unit, decimals,
                  true_v * unit, decimals, (value - true_v) * unit, (value - true_v) / sigma);
    t << line;
  };
  const kinematics::DiffDriveGeometry& built = s.robot.geometry;
  row("r_L (mm)", built.left_radius_m(), e.value[P::kLeftRadius], e.std_error(P::kLeftRadius),
      *truth.wheel_radius_left_m, 1e3, 4);
  row("r_R (mm)", built.right_radius_m(), e.value[P::kRightRadius], e.std_error(P::kRightRadius),
      *truth.wheel_radius_right_m, 1e3, 4);
  row("b (mm)", built.wheel_separation_m, e.value[P::kSeparation], e.std_error(P::kSeparation),
      truth.wheel_separation_m, 1e3, 3);
  const auto [ratio, ratio_sigma] = e.radius_ratio();
  row("r_R / r_L", built.right_radius_m() / built.left_radius_m(), ratio, ratio_sigma,
      *truth.wheel_radius_right_m / *truth.wheel_radius_left_m, 1.0, 6);
  row("IMU yaw drift (mrad/s)", 0.0, e.value[P::kYawDrift], e.std_error(P::kYawDrift),
      true_drift_rad_s, 1e3, 4);
  return t.str();
}

int run_calibrate(const CalibrateOptions& opt) {
  const scenario::Scenario s = opt.scenario.load();
  if (s.hal.backend == scenario::HalConfig::kSerial) {
    std::cerr << "ddmr calibrate: " << escaped_text(opt.scenario.config_path)
              << ": hal.backend is serial: the procedure runs on the simulated robot only, "
                 "not yet through ddmr run on the board (docs/calibration.md, \"On the real "
                 "robot\")\n";
    return kExitConfig;
  }
  const calibration::SimulatedCalibration run =
      calibration::run_simulated_calibration(s, opt.procedure, opt.tape);
  calibration::FitOptions fo;
  fo.length_sigma_m = opt.tape.reading_sigma_m();
  fo.initial = s.robot.geometry;
  const calibration::GeometryEstimate e =
      calibration::fit_geometry(run.record, run.measured_leg_lengths_m, fo);
  const kinematics::DiffDriveGeometry truth = calibration::true_geometry(s);
  const double true_drift =
      s.plant == scenario::PlantKind::kRealistic ? s.realistic.imu_yaw_drift_rad_s : 0.0;

  std::ostringstream report;
  const bool realistic = s.plant == scenario::PlantKind::kRealistic;
  char line[512];
  std::snprintf(line, sizeof line,
                "Calibration run on the %s plant%s at %.0f Hz, %.1f s: %d x (straight +%g m,\n"
                "straight -%g m, spin +%g turns, spin -%g turns), a %g s stop before and after "
                "each leg.\n",
                realistic ? "realistic" : "ideal",
                realistic ? (" (seed " + std::to_string(s.realistic.seed) + ")").c_str() : "",
                s.control_rate_hz, run.duration_s, opt.procedure.repeats, opt.procedure.straight_m,
                opt.procedure.straight_m, opt.procedure.spin_turns, opt.procedure.spin_turns,
                opt.procedure.rest_s);
  report << line;
  std::snprintf(line, sizeof line,
                "The straight legs as measured by hand (the simulated floor's truth + N(0, %g "
                "mm),\nread to %g mm), m:",
                opt.tape.sigma_m * 1e3, opt.tape.resolution_m * 1e3);
  report << line;
  for (const double l : run.measured_leg_lengths_m) {
    std::snprintf(line, sizeof line, " %.3f", l);
    report << line;
  }
  report << "\n\n" << result_table(s, e, truth, true_drift) << "\n";
  std::snprintf(line, sizeof line,
                "%d equations, %d degrees of freedom. The residuals' scatter against the stated\n"
                "noise: stops' yaw %.2f (the IMU's scatter at rest), legs' turns %.2f, legs'\n"
                "lengths %.2f (the tape's sigma); a group above 1 was weighted down to match.\n",
                e.equations, e.degrees_of_freedom, e.noise_scale[0], e.noise_scale[1],
                e.noise_scale[2]);
  report << line
         << "As built: robot.wheel_radius_m and robot.wheel_separation_m of the file.\n"
            "Estimated: least squares on the run's encoder counts, IMU yaw and measured legs;\n"
            "+- 1 sigma: its standard error, from the residuals. Truth: the simulated plant's\n"
            "(as built x plant.wheel_radius_scale_left/_right and plant.wheel_separation_scale;\n"
            "plant.imu_yaw_drift_rad_s). In sigmas: (estimated - truth) / sigma.\n";
  std::cout << report.str();

  if (!opt.out_path.empty()) {
    using P = calibration::GeometryEstimate;
    const std::vector<config::ConfigSetting> settings{
        {"robot.calibrated.wheel_radius_left_m", e.value[P::kLeftRadius]},
        {"robot.calibrated.wheel_radius_right_m", e.value[P::kRightRadius]},
        {"robot.calibrated.wheel_separation_m", e.value[P::kSeparation]},
    };
    const std::string header = "Written by: " + command_line(opt) + "\n" + report.str();
    std::ofstream out(opt.out_path);
    out << config::edited_config_yaml(opt.scenario.config_path, settings, header);
    out.close();
    if (!out) {
      std::cerr << "ddmr calibrate: cannot write " << escaped_text(opt.out_path) << "\n";
      return kExitRuntime;
    }
    std::printf("wrote %s\n", escaped_text(opt.out_path).c_str());
  }
  return kExitOk;
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Estimate the wheel radii and separation from a calibration run (docs/calibration.md)");
  opt->scenario.add_to(*cmd, false);
  cmd->add_option("--out", opt->out_path, "Write the config with the calibrated geometry");
  cmd->add_option("--plant", opt->scenario.plant, "Override plant.kind")
      ->check(CLI::IsMember({"ideal", "realistic"}));
  cmd->add_option("--seed", opt->scenario.seed, "Override plant.seed (and the tape's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--rate-hz", opt->scenario.rate_hz, "Override the control rate")
      ->check(CLI::Range(1.0, 100000.0));
  cmd->add_option("--repeats", opt->procedure.repeats,
                  "Rounds of (straight +, straight -, spin +, spin -)")
      ->check(CLI::Range(1, 50));
  cmd->add_option("--straight-m", opt->procedure.straight_m, "Length of each straight leg")
      ->check(CLI::Range(0.2, 20.0));
  cmd->add_option("--spin-turns", opt->procedure.spin_turns, "Turns of each spin")
      ->check(CLI::Range(0.25, 20.0));
  cmd->add_option("--tape-sigma-m", opt->tape.sigma_m,
                  "Standard deviation of a hand-measured leg length")
      ->check(CLI::Range(0.0, 0.1));
  cmd->callback([opt, &exit_code] {
    exit_code = guarded("ddmr calibrate", [&] { return run_calibrate(*opt); });
  });
}

}  // namespace ddmr::app
