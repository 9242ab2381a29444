#include "run_command.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "ddmr/rt/rt_thread.hpp"
#include "ddmr/runtime/run_session.hpp"
#include "ddmr/scenario/scenario_builder.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"
#include "ddmr/telemetry/ros2_namespace.hpp"
#include "ddmr/text/untrusted_text.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "mcap_output.hpp"
#include "output_claim.hpp"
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

const char* sigabbrev(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
  }
  return "a signal";
}

void print_warning(const std::string& w) {
  std::fprintf(stderr,
               "ddmr run: warning: %s. Real-time guarantees are off; run as root or see "
               "docs/realtime.md, and use --require-rt to make this fatal.\n",
               escaped_text(w).c_str());
}

struct RunCliOptions {
  ScenarioOverrides scenario;
  std::string csv_path;
  std::string summary_json_path;
  std::string mcap_path;
  bool require_rt = false;
  bool no_rt = false;
  bool quiet = false;
  bool no_dds = false;
  int domain = -1;
  std::string robot_id;
  std::vector<double> offset_m;
  std::string discovery_server;
  std::string report_dir;
};

int finish_run(const RunCliOptions& opt, int code) {
  if (!opt.report_dir.empty() && code != kExitConfig) {
    if (run_report(opt.csv_path, opt.report_dir, "ddmr run: " + opt.scenario.config_path) != 0) {
      std::cerr << "ddmr run: the report failed\n";
      return code == kExitOk ? kExitRuntime : code;
    }
    std::printf("report                %s/summary.md\n", escaped_text(opt.report_dir).c_str());
  }
  return code;
}

/// The command line's overrides of the scenario, and the checks of what it asks for. Returns
/// the exit code when the run cannot start (an error printed), else nothing.
std::optional<int> apply_command_line(const RunCliOptions& opt, scenario::Scenario& scenario) {
  if (opt.no_rt && (opt.require_rt || scenario.run.require_rt)) {
    std::cerr << "ddmr run: --no-rt contradicts "
              << (opt.require_rt ? "--require-rt"
                                 : escaped_text(scenario.source) + ": run.require_rt: true")
              << "\n";
    return kExitConfig;
  }
  if (!opt.robot_id.empty()) {
    scenario.telemetry.robot_id = opt.robot_id;
    // Named on the command line as in the file: a duplicate is refused unless the file
    // writes duplicate_robot_id: warn.
    if (!scenario.telemetry.duplicate_robot_id_written) {
      scenario.telemetry.warn_on_duplicate_robot_id = false;
    }
  }
  if (!opt.offset_m.empty()) {
    scenario.trajectory.offset_m = {opt.offset_m[0], opt.offset_m[1]};
  }
  if (!opt.discovery_server.empty()) {
    scenario.telemetry.discovery_server = opt.discovery_server;
  }
  if (opt.scenario.rate_hz > 0.0) {
    if (opt.scenario.rate_hz > 1000.0) {
      std::cerr << "ddmr run: --rate-hz must be <= 1000\n";
      return kExitConfig;
    }
    scenario.set_control_rate_hz(opt.scenario.rate_hz);
    if (scenario.run.cycle == scenario::RunConfig::Cycle::kSensor) {
      const bool serial = scenario.hal.backend == scenario::HalConfig::kSerial;
      const double report_hz =
          serial ? scenario.hal.serial_report_rate_hz : scenario.hal.report_rate_hz;
      if (std::abs(report_hz - opt.scenario.rate_hz) > 1e-9 * report_hz) {
        std::cerr << "ddmr run: --rate-hz " << opt.scenario.rate_hz << " must equal hal."
                  << (serial ? "serial" : "simulated") << ".report_rate_hz (" << report_hz
                  << " Hz) with run.cycle: sensor (each report releases one control cycle)\n";
        return kExitConfig;
      }
    }
  }
  if (scenario.control_rate_hz > 1000.0) {
    std::cerr << "ddmr run: " << escaped_text(scenario.source)
              << ": control_rate_hz: " << scenario.control_rate_hz
              << " Hz is above the 1000 Hz ddmr run supports\n";
    return kExitConfig;
  }
  return std::nullopt;
}

/// The session builds the curve again; its load-time warnings are printed here.
void print_curve_warnings(const RunCliOptions& opt, const scenario::Scenario& scenario) {
  std::vector<std::string> curve_warnings;
  (void)scenario::build_curve(scenario.trajectory, curve_warnings);
  for (const auto& w : curve_warnings) {
    std::cerr << "ddmr run: warning: " << escaped_text(opt.scenario.config_path) << ": "
              << escaped_text(w) << "\n";
  }
}

/// Every way of stopping is a safe stop: the control thread commands zero, the CSV is
/// flushed and the summary printed (to stderr when stdout is gone). A closed stdout is an
/// EPIPE on the next status line, not a SIGPIPE that would kill the run mid-command.
void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    sigaction(sig, &sa, nullptr);
  }
  std::signal(SIGPIPE, SIG_IGN);
}

/// The DDS side of a run: the participant, the queue of operator commands it feeds the
/// control thread, and the look for a duplicate robot id beside the run. The members are
/// destroyed in reverse: the look is joined before `dds` goes.
struct DdsSide {
  std::unique_ptr<telemetry::DdsTelemetry> dds;
  rt::SpscQueue<runtime::OperatorCommand> operator_commands{64};  // DDS -> control thread
  std::jthread duplicate_watch;
  int state_every_n = 1;
};

/// Starts DDS telemetry when the scenario asks for it (and --no-dds does not refuse it).
/// Returns the exit code when the run cannot start (an error printed), else nothing.
std::optional<int> start_dds(const RunCliOptions& opt, const scenario::Scenario& scenario,
                             DdsSide& side) {
  if (!scenario.telemetry.dds || opt.no_dds) {
    return std::nullopt;
  }
  telemetry::DdsConfig dc;
  dc.domain_id = opt.domain >= 0 ? opt.domain : scenario.telemetry.domain_id;
  dc.robot_id = scenario.telemetry.robot_id;
  dc.profile_file = scenario.telemetry.profile_file;
  dc.discovery_server = scenario.telemetry.discovery_server;
  dc.ros2_compat = scenario.telemetry.ros2_compat;
  dc.keystore = scenario.telemetry.keystore;
  dc.enclave = scenario.telemetry.enclave;
  if (dc.ros2_compat && telemetry::ros2_namespace(dc.robot_id) != dc.robot_id) {
    std::cerr << "ddmr run: note: robot id '" << text::escaped(dc.robot_id)
              << "' is ROS 2 namespace /" << telemetry::ros2_namespace(dc.robot_id)
              << " (ROS 2 names hold only letters, digits and single underscores, and no "
                 "token starts with a digit; docs/telemetry.md)\n";
  }
  try {
    side.dds = std::make_unique<telemetry::DdsTelemetry>(dc, &side.operator_commands);
  } catch (const telemetry::DdsSecurityError& e) {
    // Fail closed: never plain DDS when security is configured.
    std::cerr << "ddmr run: error: DDS Security: " << escaped_text(e.what()) << "\n";
    return kExitConfig;
  } catch (const telemetry::DdsError& e) {
    std::cerr << "ddmr run: error: DDS telemetry: " << escaped_text(e.what()) << "\n";
    return kExitRuntime;
  }
  // Two robots with one id: their states, events and commands would mix. Refused: the
  // run waits for the answer; warned: the answer comes during the run, which starts at once.
  if (!scenario.telemetry.warn_on_duplicate_robot_id) {
    if (side.dds->robot_id_taken()) {
      std::cerr << "ddmr run: error: robot id '" << text::escaped(dc.robot_id)
                << "' is already on DDS domain " << dc.domain_id
                << ": another robot publishes it; give this one its own telemetry.robot_id "
                   "(or set telemetry.duplicate_robot_id: warn)\n";
      return kExitConfig;
    }
  } else {
    side.duplicate_watch = std::jthread([d = side.dds.get(), dc] {
      if (d->robot_id_taken(3000, 10000)) {  // beside the run: no hurry, a longer look
        std::fprintf(stderr,
                     "ddmr run: WARNING: robot id '%s' is already on DDS domain %d: another "
                     "robot publishes it; monitors will mix the two and both will obey ddmr "
                     "ctl commands for it\n",
                     text::escaped(dc.robot_id).c_str(), dc.domain_id);
      }
    });
  }
  const double rate = std::min(scenario.telemetry.state_rate_hz, scenario.control_rate_hz);
  side.state_every_n = std::max(1, static_cast<int>(std::lround(scenario.control_rate_hz / rate)));
  return std::nullopt;
}

runtime::RunOptions session_options(const RunCliOptions& opt, DdsSide& side,
                                    runtime::TelemetrySink* recorder) {
  runtime::RunOptions ro;
  ro.sink = side.dds.get();
  ro.recorder = recorder;
  ro.operator_commands = side.dds ? &side.operator_commands : nullptr;
  ro.state_every_n = side.state_every_n;
  ro.csv_path = opt.csv_path;
  ro.require_rt = opt.require_rt;
  ro.realtime = !opt.no_rt;
  ro.status_out = opt.quiet ? nullptr : stdout;
  ro.stop_signal = &g_stop;
  return ro;
}

/// The summary, the loop's report, the board's last event, the scheduling and a stopped
/// telemetry thread, on `out_file` (stdout, or stderr when stdout is gone); the summary JSON.
/// False when the summary JSON could not be written (the error printed).
bool print_outcome(const RunCliOptions& opt, runtime::RunOutcome& out, std::FILE* out_file,
                   std::ostream& out_stream) {
  if (out.state == runtime::RunState::kFault && out.fault == runtime::Fault::kEstimateLost) {
    char what[96];
    std::snprintf(what, sizeof what, "the estimate, lost at t = %.2f s (errors after it unknown)",
                  out.estimate_lost_at_s);
    out.summary.measured_against = what;
  } else {
    out.summary.measured_against = out.ground_truth
                                       ? "the simulated robot's ground truth"
                                       : "the estimate (this backend has no ground truth)";
  }
  std::fprintf(out_file, "\n");
  std::fflush(out_file);
  runlog::print_summary(out_stream, out.summary);
  out_stream.flush();
  runtime::print_loop_report(out_file, out.loop);
  // The link's texts are printable: escaped where the HAL copied them (link_status.hpp).
  const hal::LinkStatus& ls = out.link_status;
  if (ls.last_event[0] != '\0') {
    std::fprintf(out_file, "board                 %s\n", ls.last_event);
  }
  std::fprintf(out_file, "scheduling            %s, memory %s\n",
               out.realtime ? "SCHED_FIFO" : "normal (not real-time)",
               out.memory_locked ? "locked" : "not locked");
  if (!out.telemetry_stopped.empty()) {
    // The robot went on without telemetry: the figures above end where it stopped.
    std::fprintf(out_file, "telemetry             %s (the run went on without it)\n",
                 escaped_text(out.telemetry_stopped).c_str());
    std::fprintf(stderr, "ddmr run: warning: %s; the run went on without telemetry\n",
                 escaped_text(out.telemetry_stopped).c_str());
  }
  if (!opt.summary_json_path.empty()) {
    std::ofstream json(opt.summary_json_path);
    runlog::write_summary_json(json, out.summary, runtime::loop_counters(out.loop));
    errno = 0;
    json.close();  // a full disk shows only when the buffer goes out
    if (!json) {
      std::cerr << "ddmr run: error writing " << escaped_text(opt.summary_json_path)
                << (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()) << "\n";
      return false;
    }
  }
  return true;
}

/// The result line and the exit code: a lost I/O thread, a fault, an operator's stop, a
/// signal or a closed stdout, recovered link losses, or a completed run.
int result_of(const runtime::RunOutcome& out, std::FILE* out_file) {
  const hal::LinkStatus& ls = out.link_status;
  if (!out.io_failure.empty()) {
    // Whatever the control thread's state: without the I/O thread it had no link.
    std::fprintf(stderr,
                 "ddmr run: fault: %s; the link was lost: a zero command was tried on it and "
                 "the run stopped\n",
                 escaped_text(out.io_failure).c_str());
    std::fprintf(out_file, "result                fault: %s\n",
                 escaped_text(out.io_failure).c_str());
    return kExitRuntime;
  }
  if (out.state == runtime::RunState::kFault) {
    if (out.fault == runtime::Fault::kEstimateLost) {
      std::fprintf(stderr,
                   "ddmr run: fault: estimate lost at t = %.2f s: %s; the motors were commanded "
                   "to zero and the run stopped\n",
                   out.estimate_lost_at_s,
                   out.summary.estimate_health.level == estimation::EstimateLevel::kLost
                       ? estimation::reason_text(out.summary.estimate_health.reason)
                   : ls.odometry_break[0] != '\0' ? ls.odometry_break
                                                  : "the board's encoder counts broke");
    } else if (out.fault == runtime::Fault::kLinkRefused) {
      std::fprintf(stderr, "ddmr run: fault: the board was refused: %s; the motors were stopped\n",
                   ls.last_error);
    } else {
      std::fprintf(stderr, "ddmr run: fault: %s; the motors were commanded to zero\n",
                   runtime::describe(out.fault));
    }
    std::fprintf(out_file, "result                fault: %s\n", runtime::describe(out.fault));
    return kExitRuntime;
  }
  if (out.stopped_by_operator) {
    std::fprintf(stderr,
                 "ddmr run: stopped by an operator (ddmr ctl stop) before the end of the "
                 "trajectory\n");
    return kExitOperatorStop;
  }
  if (out.stopped_by_request) {
    const int sig = g_signal.load();
    if (sig == 0 && out.status_output_failed) {
      std::fprintf(stderr,
                   "ddmr run: stdout was closed (EPIPE): stopped safely before the end of the "
                   "trajectory\n");
      return 128 + SIGPIPE;
    }
    std::fprintf(stderr, "ddmr run: stopped by %s before the end of the trajectory\n",
                 sig == 0 ? "SIGINT" : sigabbrev(sig));
    return 128 + (sig == 0 ? SIGINT : sig);
  }
  if (out.loop.link_faults > 0) {
    std::fprintf(out_file,
                 "result                completed after %llu link losses (recovered; the "
                 "odometry was continuous across %s)\n",
                 static_cast<unsigned long long>(out.loop.link_faults),
                 out.loop.link_faults == 1 ? "it" : "them");
    return kExitRecoveredFault;
  }
  std::fprintf(out_file, "result                completed\n");
  return kExitOk;
}

int run(RunCliOptions opt) {
  if (!opt.report_dir.empty() && opt.csv_path.empty()) {
    std::filesystem::create_directories(opt.report_dir);
    opt.csv_path = opt.report_dir + "/run.csv";
  }
  scenario::Scenario scenario = opt.scenario.load();
  if (const std::optional<int> code = apply_command_line(opt, scenario)) {
    return *code;
  }
  print_curve_warnings(opt, scenario);
  // Claimed before the robot moves: an output that cannot be written, or that another run
  // writes, ends the command now, not after the run.
  const OutputClaim csv_claim("--csv", opt.csv_path);
  const OutputClaim json_claim("--summary-json", opt.summary_json_path);
  const OutputClaim mcap_claim("--mcap", opt.mcap_path);
  const std::unique_ptr<recording::McapRecorder> mcap = open_mcap(opt.mcap_path, scenario, true);
  install_stop_signals();

  DdsSide dds;
  if (const std::optional<int> code = start_dds(opt, scenario, dds)) {
    return *code;
  }
  runtime::RunOutcome out;
  try {
    out = runtime::run_session(scenario, session_options(opt, dds, mcap.get()), print_warning);
  } catch (const rt::RtError& e) {
    std::cerr << "ddmr run: error: real-time set-up required (--require-rt) but refused: "
              << escaped_text(e.what()) << "\n";
    return kExitRuntime;
  } catch (const runtime::RunError& e) {
    std::cerr << "ddmr run: error: " << escaped_text(e.what()) << "\n";
    return kExitRuntime;
  }
  // With stdout closed the summary still reaches the operator, on stderr.
  std::FILE* out_file = out.status_output_failed ? stderr : stdout;
  std::ostream& out_stream = out.status_output_failed ? std::cerr : std::cout;
  const bool json_written = print_outcome(opt, out, out_file, out_stream);
  // A recording given up during the run (said then) or failing to close fails the command.
  const bool mcap_written = close_mcap(mcap.get(), "ddmr run") && out.recording_stopped.empty();
  const int code = finish_run(opt, result_of(out, out_file));
  return (!json_written || !mcap_written) && code == kExitOk ? kExitRuntime : code;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Real-time controller: SCHED_FIFO control thread, I/O and telemetry threads");
  opt->scenario.add_to(*cmd, true);
  cmd->add_option("--csv", opt->csv_path, "Write one row per control period (columns of sim)");
  cmd->add_option("--summary-json", opt->summary_json_path, "Write the summary as JSON");
  cmd->add_option("--mcap", opt->mcap_path,
                  "Record the run as MCAP, from the telemetry thread (docs/foxglove.md)");
  cmd->add_flag("--require-rt", opt->require_rt,
                "Fail instead of warning when SCHED_FIFO or mlockall is refused");
  cmd->add_flag("--no-rt", opt->no_rt,
                "Normal priority, no pinning, no mlockall (many simulated robots on one host)");
  cmd->add_flag("--quiet", opt->quiet, "No live status line");
  cmd->add_flag("--no-dds", opt->no_dds, "Do not publish telemetry on DDS");
  cmd->add_option("--report", opt->report_dir, "Also write the figures and summary.md here");
  cmd->add_option("--domain", opt->domain, "Override telemetry.domain_id")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--robot-id", opt->robot_id, "Override telemetry.robot_id")->check(robot_id());
  cmd->add_option("--offset-m", opt->offset_m, "Override trajectory.offset_m: X,Y in metres")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Validator(
          [](std::string& v) {
            // CLI::Range lets NaN through; the curve would then fail with a vaguer line.
            double x = 0.0;
            return CLI::detail::lexical_cast(v, x) && std::isfinite(x) && std::abs(x) <= 1e4
                       ? std::string()
                       : "'" + v + "': each of X,Y must be a finite number of metres, |v| <= 1e4";
          },
          "X,Y"));
  cmd->add_option("--discovery-server", opt->discovery_server,
                  "Override telemetry.discovery_server: IPV4:PORT (docs/telemetry.md)")
      ->check(discovery_server_address());
  cmd->callback([opt, &exit_code] { exit_code = guarded("ddmr run", [&] { return run(*opt); }); });
}

}  // namespace ddmr::app
