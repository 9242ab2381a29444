#include "monitor_command.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "ddmr/telemetry/dds_monitor.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/fleet_roster.hpp"
#include "ddmr/telemetry/monitor_lines.hpp"
#include "ddmr/text/untrusted_text.hpp"
#include "dds_command.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "web_monitor.hpp"

namespace ddmr::app {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_monitor_signal(int) {
  g_interrupted.store(true);
}

struct MonitorOptions {
  int domain = 0;
  std::string robot;
  long count = 0;
  std::string csv_path;
  double timeout_s = 10.0;
  std::string profile_file;
  std::string discovery_server;
  std::string keystore;
  std::string enclave;
  std::string web;  ///< --web [ADDR:]PORT
};

// The one place the monitor's options become its DDS participant's, for both views.
telemetry::DdsConfig dds_config(const MonitorOptions& opt) {
  telemetry::DdsConfig dc;
  dc.domain_id = opt.domain;
  dc.profile_file = opt.profile_file;
  dc.discovery_server = opt.discovery_server;
  dc.keystore = opt.keystore;
  dc.enclave = opt.enclave;
  return dc;
}

int run_monitor(const MonitorOptions& opt) {
  // Before the participant: a signal while it is created is not lost.
  std::signal(SIGINT, on_monitor_signal);
  std::signal(SIGTERM, on_monitor_signal);
  telemetry::DdsMonitor monitor(dds_config(opt), opt.robot, [](const std::string& line) {
    std::fprintf(stderr, "ddmr monitor: %s\n", line.c_str());  // escaped by the boundary
  });
  // The count of what the boundary refused, said once at the end (each sender's first
  // rejection was reported as it came).
  const auto finish = [&monitor](int rc) {
    if (const std::uint64_t n = monitor.rejected(); n > 0) {
      std::fprintf(stderr, "ddmr monitor: %llu received samples rejected (docs/security.md)\n",
                   static_cast<unsigned long long>(n));
    }
    return rc;
  };
  std::ofstream csv;
  if (!opt.csv_path.empty()) {
    csv.open(opt.csv_path);
    if (!csv) {
      std::cerr << "ddmr monitor: cannot write " << escaped_text(opt.csv_path) << "\n";
      return kExitRuntime;
    }
    csv << telemetry::state_csv_header();
  }
  const bool live = opt.count == 0 && isatty(STDOUT_FILENO) == 1;
  if (!live) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // one line per sample, as it arrives (tail -f)
  }
  const auto start = std::chrono::steady_clock::now();
  auto last_draw = start;
  telemetry::FleetRoster roster;
  const auto ns_of = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  };
  std::deque<telemetry::Event> events;
  std::uint64_t samples = 0;
  bool anything = false;
  while (!g_interrupted.load()) {
    (void)monitor.wait(100);
    const std::int64_t arrived_ns = ns_of(std::chrono::steady_clock::now());
    while (auto e = monitor.take_event()) {
      anything = true;
      roster.on_event(*e, arrived_ns);
      if (!live) {
        std::fputs(telemetry::format_event_line(*e).c_str(), stdout);
      }
      events.push_back(*e);
      if (events.size() > 8) {
        events.pop_front();
      }
    }
    while (auto l = monitor.take_stats()) {
      anything = true;
      roster.on_stats(*l, arrived_ns);
      if (!live && opt.count == 0) {
        // With --count only state lines are counted and shown.
        std::fputs(telemetry::format_stats_line(*l).c_str(), stdout);
      }
    }
    while (auto s = monitor.take_state()) {
      anything = true;
      ++samples;
      roster.on_state(*s, arrived_ns);
      if (csv.is_open()) {
        csv << telemetry::format_state_csv_row(*s);
      }
      if (!live) {
        std::fputs(telemetry::format_state_line(*s).c_str(), stdout);
      }
      if (opt.count > 0 && samples >= static_cast<std::uint64_t>(opt.count)) {
        std::fflush(stdout);
        return finish(kExitOk);
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (!anything && now - start > std::chrono::duration<double>(opt.timeout_s)) {
      std::cerr << "ddmr monitor: nothing arrived on DDS domain " << opt.domain
                << (opt.robot.empty() ? "" : " for robot " + text::escaped(opt.robot)) << " within "
                << opt.timeout_s << " s (" << monitor.matched_writers() << " writers matched)\n";
      return finish(kExitRuntime);
    }
    if (live && now - last_draw > std::chrono::milliseconds(250)) {
      (void)roster.expire(ns_of(now));
      telemetry::LiveViewHeader header;
      header.domain = opt.domain;
      header.robot = opt.robot;
      header.samples = samples;
      std::printf("\033[H\033[J");  // home, clear: the view is drawn anew
      std::fputs(telemetry::format_live_view(roster, ns_of(now), events, header).c_str(), stdout);
      std::fflush(stdout);
      last_draw = now;
    }
  }
  return finish(anything ? kExitOk : kExitRuntime);
}

}  // namespace

void add_monitor_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MonitorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "monitor", "Subscribe to a robot's DDS telemetry from any machine on the network");
  cmd->add_option("--domain", opt->domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--robot", opt->robot, "Show only this robot id")->check(robot_id());
  cmd->add_option("--count", opt->count, "Print N state samples (one line each) and exit")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--csv", opt->csv_path, "Also write the state samples to a CSV file");
  cmd->add_option("--timeout", opt->timeout_s, "Exit != 0 if nothing arrives within S seconds")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--profile", opt->profile_file, "Fast DDS XML profile (config/dds/*.xml)");
  cmd->add_option("--discovery-server", opt->discovery_server,
                  "Discover through this Fast DDS Discovery Server (docs/telemetry.md)")
      ->check(discovery_server_address());
  cmd->add_option("--keystore", opt->keystore, "DDS Security keystore (docs/security.md)");
  cmd->add_option("--enclave", opt->enclave, "This monitor's enclave in the keystore");
  auto* web = cmd->add_option("--web", opt->web,
                              "Serve the web view on [ADDR:]PORT (127.0.0.1 unless ADDR; port 0 "
                              "picks a free one) until interrupted");
  web->excludes(cmd->get_option("--count"))->excludes(cmd->get_option("--csv"));
  cmd->callback([opt, &exit_code] {
    exit_code = guarded("ddmr monitor", [&] {
      return run_dds_command("ddmr monitor", opt->keystore, opt->enclave, [&] {
        if (!opt->web.empty()) {
          WebMonitorOptions w;
          w.dds = dds_config(*opt);
          w.robot = opt->robot;
          w.listen = opt->web;
          return run_web_monitor(w);
        }
        return run_monitor(*opt);
      });
    });
  });
}

}  // namespace ddmr::app
