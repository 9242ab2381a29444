#include "ctl_command.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "ddmr/telemetry/dds_operator.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/sample_check.hpp"
#include "ddmr/text/untrusted_text.hpp"
#include "dds_command.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"

namespace ddmr::app {
namespace {

std::atomic<bool> g_ctl_stop{false};
extern "C" void on_ctl_signal(int) {
  g_ctl_stop.store(true);
}

struct CtlOptions {
  int domain = 0;
  std::string robot = "ddmr";
  std::string profile_file;
  std::string discovery_server;
  std::string keystore;
  std::string enclave;
  std::string action;
  double timeout_s = 10.0;
  double period_s = 0.1;
};

int run_ctl(const CtlOptions& opt) {
  using runtime::OperatorCommandKind;
  static const std::map<std::string, OperatorCommandKind> kActions{
      {"pause", OperatorCommandKind::kPause}, {"resume", OperatorCommandKind::kResume},
      {"stop", OperatorCommandKind::kStop},   {"estop", OperatorCommandKind::kEStop},
      {"reset", OperatorCommandKind::kReset}, {"heartbeat", OperatorCommandKind::kHeartbeat}};
  const OperatorCommandKind kind = kActions.at(opt.action);
  telemetry::DdsConfig dc;
  dc.domain_id = opt.domain;
  dc.profile_file = opt.profile_file;
  dc.discovery_server = opt.discovery_server;
  dc.keystore = opt.keystore;
  dc.enclave = opt.enclave;
  telemetry::DdsOperator op(dc, opt.robot, [](const std::string& line) {
    std::fprintf(stderr, "ddmr ctl: %s\n", line.c_str());  // escaped by the boundary
  });
  const int timeout_ms = static_cast<int>(std::lround(opt.timeout_s * 1e3));
  if (!op.wait_for_robot(timeout_ms)) {
    std::cerr << "ddmr ctl: no robot '" << opt.robot << "' on DDS domain " << opt.domain
              << " (no state from it, or it does not read commands, within " << opt.timeout_s
              << " s): " << opt.action << " not sent\n";
    return kExitRuntime;
  }
  if (kind == OperatorCommandKind::kHeartbeat) {
    // Until a signal: the deadman of a robot with run.operator_heartbeat_s holds it when
    // this process stops sending.
    std::signal(SIGINT, on_ctl_signal);
    std::signal(SIGTERM, on_ctl_signal);
    std::printf("heartbeat to robot %s every %.3f s\n", opt.robot.c_str(), opt.period_s);
    std::fflush(stdout);
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(opt.period_s));
    auto next = std::chrono::steady_clock::now();
    while (!g_ctl_stop.load()) {
      (void)op.send(kind);
      next += period;
      std::this_thread::sleep_until(next);
    }
    return kExitOk;
  }
  const std::uint32_t seq = op.send(kind);
  const auto ack = op.wait_ack(seq, timeout_ms);
  if (!ack) {
    std::cerr << "ddmr ctl: robot '" << opt.robot << "' did not acknowledge " << opt.action
              << " seq=" << seq << " within " << opt.timeout_s << " s\n";
    return kExitRuntime;
  }
  const bool accepted = ack->kind() == telemetry::EVENT_KIND_COMMAND;
  std::printf("%s %s: %s\n", opt.robot.c_str(), accepted ? "accepted" : "refused",
              text::escaped(ack->text(), telemetry::kEventTextMaxBytes * 4).c_str());
  return accepted ? kExitOk : kExitRuntime;
}

}  // namespace

void add_ctl_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CtlOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ctl", "Operator command to a running robot: pause, resume, stop, estop, reset, heartbeat");
  cmd->add_option("action", opt->action, "pause|resume|stop|estop|reset|heartbeat")
      ->required()
      ->check(CLI::IsMember({"pause", "resume", "stop", "estop", "reset", "heartbeat"}));
  cmd->add_option("--robot", opt->robot, "The robot id (telemetry.robot_id)")->check(robot_id());
  cmd->add_option("--domain", opt->domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--profile", opt->profile_file, "Fast DDS XML profile (config/dds/*.xml)");
  cmd->add_option("--discovery-server", opt->discovery_server,
                  "Discover through this Fast DDS Discovery Server (docs/telemetry.md)")
      ->check(discovery_server_address());
  cmd->add_option("--keystore", opt->keystore, "DDS Security keystore (docs/security.md)");
  cmd->add_option("--enclave", opt->enclave, "This operator's enclave in the keystore");
  cmd->add_option("--timeout", opt->timeout_s,
                  "Wait this long for the robot, then for its acknowledgement")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--period", opt->period_s, "heartbeat: seconds between heartbeats")
      ->check(CLI::Range(0.001, 60.0));
  cmd->callback([opt, &exit_code] {
    exit_code = guarded("ddmr ctl", [&] {
      return run_dds_command("ddmr ctl", opt->keystore, opt->enclave,
                             [&] { return run_ctl(*opt); });
    });
  });
}

}  // namespace ddmr::app
