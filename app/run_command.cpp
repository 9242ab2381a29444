#include "run_command.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "ddmr/rt/rt_thread.hpp"
#include "ddmr/runtime/run_session.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"
#include "exit_codes.hpp"
#include "report_runner.hpp"
#include "scenario_overrides.hpp"

namespace ddmr::app {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_stop.store(true, std::memory_order_relaxed);
}

void print_warning(const std::string& w) {
  std::fprintf(stderr,
               "ddmr run: warning: %s. Real-time guarantees are off; run as root or see "
               "docs/realtime.md, and use --require-rt to make this fatal.\n",
               w.c_str());
}

struct RunCliOptions {
  ScenarioOverrides scenario;
  std::string csv_path;
  std::string summary_json_path;
  bool require_rt = false;
  bool quiet = false;
  bool no_dds = false;
  int domain = -1;
  std::string report_dir;
};

int finish_run(const RunCliOptions& opt, int code) {
  if (!opt.report_dir.empty() && code != kExitConfig) {
    if (run_report(opt.csv_path, opt.report_dir, "ddmr run: " + opt.scenario.config_path) != 0) {
      std::cerr << "ddmr run: the report failed\n";
      return code == kExitOk ? kExitRuntime : code;
    }
    std::printf("report                %s/summary.md\n", opt.report_dir.c_str());
  }
  return code;
}

int run(RunCliOptions opt) {
  if (!opt.report_dir.empty() && opt.csv_path.empty()) {
    std::filesystem::create_directories(opt.report_dir);
    opt.csv_path = opt.report_dir + "/run.csv";
  }
  sim::Scenario scenario = opt.scenario.load();
  if (opt.scenario.rate_hz > 0.0) {
    if (opt.scenario.rate_hz > 1000.0) {
      std::cerr << "ddmr run: --rate-hz must be <= 1000\n";
      return kExitConfig;
    }
    scenario.run.rate_hz = opt.scenario.rate_hz;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::unique_ptr<telemetry::DdsTelemetry> dds;
  int state_every_n = 1;
  if (scenario.telemetry.dds && !opt.no_dds) {
    telemetry::DdsConfig dc;
    dc.domain_id = opt.domain >= 0 ? opt.domain : scenario.telemetry.domain_id;
    dc.robot_id = scenario.telemetry.robot_id;
    dc.profile_file = scenario.telemetry.profile_file;
    dc.ros2_compat = scenario.telemetry.ros2_compat;
    try {
      dds = std::make_unique<telemetry::DdsTelemetry>(dc);
    } catch (const telemetry::DdsError& e) {
      std::cerr << "ddmr run: error: DDS telemetry: " << e.what() << "\n";
      return kExitRuntime;
    }
    const double rate = std::min(scenario.telemetry.state_rate_hz, scenario.run.rate_hz);
    state_every_n = std::max(1, static_cast<int>(std::lround(scenario.run.rate_hz / rate)));
  }
  runtime::RunOptions ro;
  ro.sink = dds.get();
  ro.state_every_n = state_every_n;
  ro.csv_path = opt.csv_path;
  ro.require_rt = opt.require_rt;
  ro.status_out = opt.quiet ? nullptr : stdout;
  ro.stop_signal = &g_stop;
  runtime::RunOutcome out;
  try {
    out = runtime::run_session(scenario, ro, print_warning);
  } catch (const rt::RtError& e) {
    std::cerr << "ddmr run: error: real-time set-up required (--require-rt) but refused: "
              << e.what() << "\n";
    return kExitRuntime;
  } catch (const runtime::RunError& e) {
    std::cerr << "ddmr run: error: " << e.what() << "\n";
    return kExitRuntime;
  }
  std::printf("\n");
  sim::print_summary(std::cout, out.summary);
  std::cout.flush();
  runtime::print_loop_report(stdout, out.loop);
  std::printf("errors measured from   %s\n",
              out.ground_truth ? "the simulated robot's ground truth"
                               : "the estimate (this backend has no ground truth)");
  std::printf("scheduling            %s, memory %s\n",
              out.realtime ? "SCHED_FIFO" : "normal (not real-time)",
              out.memory_locked ? "locked" : "not locked");
  if (!opt.summary_json_path.empty()) {
    std::ofstream json(opt.summary_json_path);
    sim::write_summary_json(json, out.summary);
  }
  if (out.state == runtime::RunState::kFault) {
    std::fprintf(stderr, "ddmr run: fault: %s; the motors were commanded to zero\n",
                 out.fault == runtime::Fault::kLinkLost
                     ? "sensor link lost and not back within run.max_outage_s"
                     : "no sensor frame at start");
    return finish_run(opt, kExitRuntime);
  }
  if (out.stopped_by_request) {
    const int sig = g_signal.load();
    std::fprintf(stderr, "ddmr run: stopped by %s before the end of the trajectory\n",
                 sig == SIGTERM ? "SIGTERM" : "SIGINT");
    return finish_run(opt, 128 + (sig == 0 ? SIGINT : sig));
  }
  if (out.loop.link_faults > 0) {
    std::printf("result                completed after %llu link losses (recovered)\n",
                static_cast<unsigned long long>(out.loop.link_faults));
    return finish_run(opt, kExitRecoveredFault);
  }
  std::printf("result                completed\n");
  return finish_run(opt, kExitOk);
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Real-time controller: SCHED_FIFO control thread, I/O and telemetry threads");
  opt->scenario.add_to(*cmd, true);
  cmd->add_option("--csv", opt->csv_path, "Write one row per control period (columns of sim)");
  cmd->add_option("--summary-json", opt->summary_json_path, "Write the summary as JSON");
  cmd->add_flag("--require-rt", opt->require_rt,
                "Fail instead of warning when SCHED_FIFO or mlockall is refused");
  cmd->add_flag("--quiet", opt->quiet, "No live status line");
  cmd->add_flag("--no-dds", opt->no_dds, "Do not publish telemetry on DDS");
  cmd->add_option("--report", opt->report_dir, "Also write the figures and summary.md here");
  cmd->add_option("--domain", opt->domain, "Override telemetry.domain_id")
      ->check(CLI::Range(0, 232));
  cmd->callback([opt, &exit_code] { exit_code = guarded("ddmr run", [&] { return run(*opt); }); });
}

}  // namespace ddmr::app
