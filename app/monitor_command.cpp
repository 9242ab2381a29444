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
#include <vector>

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
  std::string web;       ///< --web [ADDR:]PORT
  std::string foxglove;  ///< --foxglove [ADDR:]PORT
  std::vector<std::string> foxglove_origins;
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

// What the monitor has seen so far, for its exit status and the live view.
struct MonitorSeen {
  telemetry::FleetRoster roster;
  std::deque<telemetry::Event> events;  ///< the newest 8, for the live view
  std::uint64_t samples = 0;            ///< state samples
  bool anything = false;                ///< any sample at all
};

// t in nanoseconds since the steady clock's epoch (the roster's clock).
std::int64_t ns_of(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// rc, after saying once how many received samples the boundary refused (each sender's first
// rejection was reported as it came).
int finish_monitor(const telemetry::DdsMonitor& monitor, int rc) {
  if (const std::uint64_t n = monitor.rejected(); n > 0) {
    std::fprintf(stderr, "ddmr monitor: %llu received samples rejected (docs/security.md)\n",
                 static_cast<unsigned long long>(n));
  }
  return rc;
}

// --csv: opens it and writes the header; false (said on stderr) when it cannot be written.
bool open_csv(const std::string& path, std::ofstream& csv) {
  csv.open(path);
  if (!csv) {
    std::cerr << "ddmr monitor: cannot write " << escaped_text(path) << "\n";
    return false;
  }
  csv << telemetry::state_csv_header();
  return true;
}

// Takes every event and stats sample waiting: into the roster, and one line each on stdout
// unless `live` (stats lines only without --count, which counts and shows state lines only).
void take_events_and_stats(telemetry::DdsMonitor& monitor, const MonitorOptions& opt, bool live,
                           std::int64_t arrived_ns, MonitorSeen& seen) {
  while (auto e = monitor.take_event()) {
    seen.anything = true;
    seen.roster.on_event(*e, arrived_ns);
    if (!live) {
      std::fputs(telemetry::format_event_line(*e).c_str(), stdout);
    }
    seen.events.push_back(*e);
    if (seen.events.size() > 8) {
      seen.events.pop_front();
    }
  }
  while (auto l = monitor.take_stats()) {
    seen.anything = true;
    seen.roster.on_stats(*l, arrived_ns);
    if (!live && opt.count == 0) {
      std::fputs(telemetry::format_stats_line(*l).c_str(), stdout);
    }
  }
}

// Takes every state sample waiting: into the roster, the CSV when open, and a line on stdout
// unless `live`; true when --count samples have arrived (stdout flushed).
bool take_states(telemetry::DdsMonitor& monitor, const MonitorOptions& opt, bool live,
                 std::int64_t arrived_ns, std::ofstream& csv, MonitorSeen& seen) {
  while (auto s = monitor.take_state()) {
    seen.anything = true;
    ++seen.samples;
    seen.roster.on_state(*s, arrived_ns);
    if (csv.is_open()) {
      csv << telemetry::format_state_csv_row(*s);
    }
    if (!live) {
      std::fputs(telemetry::format_state_line(*s).c_str(), stdout);
    }
    if (opt.count > 0 && seen.samples >= static_cast<std::uint64_t>(opt.count)) {
      std::fflush(stdout);
      return true;
    }
  }
  return false;
}

// The live view, drawn anew over the terminal: the fleet as of `now`, the newest events.
void draw_live_view(const MonitorOptions& opt, std::chrono::steady_clock::time_point now,
                    MonitorSeen& seen) {
  (void)seen.roster.expire(ns_of(now));
  telemetry::LiveViewHeader header;
  header.domain = opt.domain;
  header.robot = opt.robot;
  header.samples = seen.samples;
  std::printf("\033[H\033[J");  // home, clear: the view is drawn anew
  std::fputs(telemetry::format_live_view(seen.roster, ns_of(now), seen.events, header).c_str(),
             stdout);
  std::fflush(stdout);
}

// ddmr monitor without --web: lines (or the live view on a terminal) until interrupted,
// --count state samples, or --timeout with nothing arrived.
int run_monitor(const MonitorOptions& opt) {
  // Before the participant: a signal while it is created is not lost.
  std::signal(SIGINT, on_monitor_signal);
  std::signal(SIGTERM, on_monitor_signal);
  telemetry::DdsMonitor monitor(dds_config(opt), opt.robot, [](const std::string& line) {
    std::fprintf(stderr, "ddmr monitor: %s\n", line.c_str());  // escaped by the boundary
  });
  std::ofstream csv;
  if (!opt.csv_path.empty() && !open_csv(opt.csv_path, csv)) {
    return kExitRuntime;
  }
  const bool live = opt.count == 0 && isatty(STDOUT_FILENO) == 1;
  if (!live) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // one line per sample, as it arrives (tail -f)
  }
  const auto start = std::chrono::steady_clock::now();
  auto last_draw = start;
  MonitorSeen seen;
  while (!g_interrupted.load()) {
    (void)monitor.wait(100);
    const std::int64_t arrived_ns = ns_of(std::chrono::steady_clock::now());
    take_events_and_stats(monitor, opt, live, arrived_ns, seen);
    if (take_states(monitor, opt, live, arrived_ns, csv, seen)) {
      return finish_monitor(monitor, kExitOk);
    }
    const auto now = std::chrono::steady_clock::now();
    if (!seen.anything && now - start > std::chrono::duration<double>(opt.timeout_s)) {
      std::cerr << "ddmr monitor: nothing arrived on DDS domain " << opt.domain
                << (opt.robot.empty() ? "" : " for robot " + text::escaped(opt.robot)) << " within "
                << opt.timeout_s << " s (" << monitor.matched_writers() << " writers matched)\n";
      return finish_monitor(monitor, kExitRuntime);
    }
    if (live && now - last_draw > std::chrono::milliseconds(250)) {
      draw_live_view(opt, now, seen);
      last_draw = now;
    }
  }
  return finish_monitor(monitor, seen.anything ? kExitOk : kExitRuntime);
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
  auto* fox = cmd->add_option("--foxglove", opt->foxglove,
                              "Serve every robot to Foxglove or Lichtblick (Foxglove WebSocket) on "
                              "[ADDR:]PORT (127.0.0.1 unless ADDR; port 0 picks a free one), with "
                              "or beside --web");
  fox->excludes(cmd->get_option("--count"))->excludes(cmd->get_option("--csv"));
  cmd->add_option("--foxglove-origin", opt->foxglove_origins,
                  "A web app allowed to connect to --foxglove (its exact origin, e.g. "
                  "https://app.foxglove.dev); repeatable")
      ->needs(fox);
  cmd->callback([opt, &exit_code] {
    exit_code = guarded("ddmr monitor", [&] {
      return run_dds_command("ddmr monitor", opt->keystore, opt->enclave, [&] {
        if (!opt->web.empty() || !opt->foxglove.empty()) {
          WebMonitorOptions w;
          w.dds = dds_config(*opt);
          w.robot = opt->robot;
          w.listen = opt->web;
          w.foxglove = opt->foxglove;
          w.foxglove_origins = opt->foxglove_origins;
          return run_web_monitor(w);
        }
        return run_monitor(*opt);
      });
    });
  });
}

}  // namespace ddmr::app
