#include "monitor_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "ddmr/telemetry/dds_monitor.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/fleet_roster.hpp"
#include "ddmr/telemetry/fleet_table.hpp"
#include "ddmr/telemetry/wire_enums.hpp"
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

constexpr double kDeg = 180.0 / std::numbers::pi;

void print_state_line(const telemetry::RobotState& s) {
  std::printf(
      "state robot=%s cycle=%llu t=%.3f x=%.6f y=%.6f theta=%.6f e_mm=%.3f e_theta_deg=%.3f "
      "kp=%.4f ki=%.4f kd=%.4f v=%.4f omega=%.4f link=%s state=%s\n",
      s.robot_id().c_str(), static_cast<unsigned long long>(s.cycle()), s.t_s(), s.x_m(), s.y_m(),
      s.theta_rad(), s.e_m() * 1e3, s.e_theta_rad() * kDeg, s.kp(), s.ki(), s.kd(), s.v_m_s(),
      s.omega_rad_s(), telemetry::to_string(s.link_health()), telemetry::to_string(s.run_state()));
}

void print_event_line(const telemetry::Event& e) {
  std::printf("event robot=%s number=%u kind=%s text=\"%s\"\n", e.robot_id().c_str(), e.number(),
              telemetry::to_string(e.kind()), e.text().c_str());
}

void print_stats_line(const telemetry::LoopStats& l) {
  std::printf(
      "stats robot=%s cycles=%llu overruns=%llu wake_p99_us=%.0f link_losses=%llu "
      "link_state=%s board_boot=%08x count_epoch=%08x odometry_epoch=%u crc=%llu "
      "gaps=%llu reconnects=%llu board_restarts=%llu link_error=\"%s\" "
      "board=\"%s\"\n",
      l.robot_id().c_str(), static_cast<unsigned long long>(l.cycles()),
      static_cast<unsigned long long>(l.overruns()), l.wake_p99_us(),
      static_cast<unsigned long long>(l.link_faults()), telemetry::to_string(l.link_state()),
      l.board_boot_id(), l.board_count_epoch(), l.odometry_epoch(),
      static_cast<unsigned long long>(l.crc_errors()),
      static_cast<unsigned long long>(l.sequence_gaps()),
      static_cast<unsigned long long>(l.reconnects()),
      static_cast<unsigned long long>(l.board_restarts()), l.link_error().c_str(),
      l.link_event().c_str());
}

// The robot whose detail the live view shows: --robot's, else the first live one by id.
const telemetry::RosterEntry* shown_robot(const telemetry::FleetRoster& roster,
                                          const MonitorOptions& opt) {
  if (!opt.robot.empty()) {
    return roster.find(opt.robot);
  }
  for (const telemetry::RosterEntry& r : roster.robots()) {
    if (!r.gone) {
      return &r;
    }
  }
  return roster.robots().empty() ? nullptr : &roster.robots().front();
}

// The live view: every robot of the domain, one line each, then the detail of one.
void draw_live(const telemetry::FleetRoster& roster, std::int64_t now_ns,
               const std::deque<telemetry::Event>& events, const MonitorOptions& opt,
               std::uint64_t samples) {
  std::printf("\033[H\033[J");
  std::printf("ddmr monitor  domain %d  robot %s  samples %llu\n\n", opt.domain,
              opt.robot.empty() ? "(all)" : opt.robot.c_str(),
              static_cast<unsigned long long>(samples));
  std::fputs(telemetry::format_fleet_table(roster, now_ns).c_str(), stdout);
  const telemetry::RosterEntry* shown = shown_robot(roster, opt);
  const std::optional<telemetry::RobotState> no_state;
  const std::optional<telemetry::LoopStats> no_stats;
  const std::optional<telemetry::RobotState>& s = shown != nullptr ? shown->state : no_state;
  const std::optional<telemetry::LoopStats>& l = shown != nullptr ? shown->stats : no_stats;
  std::printf("\n");
  if (s) {
    std::printf("robot %-12s  state %-8s  link %-8s  t %7.2f s  progress %5.1f %%\n",
                s->robot_id().c_str(), telemetry::to_string(s->run_state()),
                telemetry::to_string(s->link_health()), s->t_s(), 100.0 * s->progress());
    std::printf("pose       x %8.4f m  y %8.4f m  theta %8.3f deg\n", s->x_m(), s->y_m(),
                s->theta_rad() * kDeg);
    std::printf("reference  x %8.4f m  y %8.4f m  theta %8.3f deg  v %6.3f m/s  w %6.3f rad/s\n",
                s->ref_x_m(), s->ref_y_m(), s->ref_theta_rad() * kDeg, s->ref_v_m_s(),
                s->ref_omega_rad_s());
    std::printf("error      e %8.3f mm  e_x %8.3f mm  e_y %8.3f mm  e_theta %7.3f deg\n",
                s->e_m() * 1e3, s->e_x_m() * 1e3, s->e_y_m() * 1e3, s->e_theta_rad() * kDeg);
    std::printf("gains      K_P %9.4f  K_I %9.4f  K_D %9.4f\n", s->kp(), s->ki(), s->kd());
    std::printf("wheels     cmd L %7.3f R %7.3f rad/s   measured L %7.3f R %7.3f rad/s\n",
                s->wheel_left_cmd_rad_s(), s->wheel_right_cmd_rad_s(), s->wheel_left_rad_s(),
                s->wheel_right_rad_s());
  } else {
    std::printf("(no robot state yet)\n");
  }
  if (l) {
    std::printf(
        "\nloop       %llu cycles  %llu overruns  wake p50 %.0f p99 %.0f p99.9 %.0f max %.0f us"
        "  exec p99 %.0f us\n",
        static_cast<unsigned long long>(l->cycles()),
        static_cast<unsigned long long>(l->overruns()), l->wake_p50_us(), l->wake_p99_us(),
        l->wake_p999_us(), l->wake_max_us(), l->exec_p99_us());
    std::printf(
        "drops      sensor %llu  command %llu  telemetry %llu  dds %llu   link losses %llu\n",
        static_cast<unsigned long long>(l->sensor_drops()),
        static_cast<unsigned long long>(l->command_drops()),
        static_cast<unsigned long long>(l->telemetry_drops()),
        static_cast<unsigned long long>(l->dds_drops()),
        static_cast<unsigned long long>(l->link_faults()));
    std::printf(
        "link       %s  board boot %08x  count epoch %08x  odometry epoch %u  crc %llu  "
        "gaps %llu  reconnects %llu  restarts %llu\n",
        telemetry::to_string(l->link_state()), l->board_boot_id(), l->board_count_epoch(),
        l->odometry_epoch(), static_cast<unsigned long long>(l->crc_errors()),
        static_cast<unsigned long long>(l->sequence_gaps()),
        static_cast<unsigned long long>(l->reconnects()),
        static_cast<unsigned long long>(l->board_restarts()));
    if (l->link_error().c_str()[0] != '\0') {
      std::printf("           last error: %s\n", l->link_error().c_str());
    }
    if (l->link_event().c_str()[0] != '\0') {
      std::printf("           board: %s\n", l->link_event().c_str());
    }
  }
  std::printf("\nevents\n");
  for (const auto& e : events) {
    std::printf("  %-12.12s #%-3u %-13s %s\n", e.robot_id().c_str(), e.number(),
                telemetry::to_string(e.kind()), e.text().c_str());
  }
  std::fflush(stdout);
}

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
  telemetry::DdsMonitor monitor(dds_config(opt), opt.robot, [](const std::string& line) {
    std::fprintf(stderr, "ddmr monitor: %s\n", line.c_str());  // escaped by the boundary
  });
  std::signal(SIGINT, on_monitor_signal);
  std::signal(SIGTERM, on_monitor_signal);
  std::ofstream csv;
  if (!opt.csv_path.empty()) {
    csv.open(opt.csv_path);
    if (!csv) {
      std::cerr << "ddmr monitor: cannot write " << opt.csv_path << "\n";
      return kExitRuntime;
    }
    csv << "robot_id,stamp_ns,cycle,t,x,y,theta,ref_x,ref_y,ref_theta,e_x,e_y,e_theta,e,kp,ki,kd,"
           "v,omega,wheel_left_cmd,wheel_right_cmd,wheel_left,wheel_right,link,state\n";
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
        print_event_line(*e);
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
        print_stats_line(*l);  // with --count only state lines are counted and shown
      }
    }
    while (auto s = monitor.take_state()) {
      anything = true;
      ++samples;
      roster.on_state(*s, arrived_ns);
      if (csv.is_open()) {
        char line[1024];
        std::snprintf(line, sizeof line,
                      "%s,%llu,%llu,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                      "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u\n",
                      s->robot_id().c_str(), static_cast<unsigned long long>(s->stamp_ns()),
                      static_cast<unsigned long long>(s->cycle()), s->t_s(), s->x_m(), s->y_m(),
                      s->theta_rad(), s->ref_x_m(), s->ref_y_m(), s->ref_theta_rad(), s->e_x_m(),
                      s->e_y_m(), s->e_theta_rad(), s->e_m(), s->kp(), s->ki(), s->kd(), s->v_m_s(),
                      s->omega_rad_s(), s->wheel_left_cmd_rad_s(), s->wheel_right_cmd_rad_s(),
                      s->wheel_left_rad_s(), s->wheel_right_rad_s(),
                      static_cast<unsigned>(s->link_health()),
                      static_cast<unsigned>(s->run_state()));
        csv << line;
      }
      if (!live) {
        print_state_line(*s);
      }
      if (opt.count > 0 && samples >= static_cast<std::uint64_t>(opt.count)) {
        std::fflush(stdout);
        return kExitOk;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (!anything && now - start > std::chrono::duration<double>(opt.timeout_s)) {
      std::cerr << "ddmr monitor: nothing arrived on DDS domain " << opt.domain
                << (opt.robot.empty() ? "" : " for robot " + opt.robot) << " within "
                << opt.timeout_s << " s (" << monitor.matched_writers() << " writers matched)\n";
      return kExitRuntime;
    }
    if (live && now - last_draw > std::chrono::milliseconds(250)) {
      (void)roster.expire(ns_of(now));
      draw_live(roster, ns_of(now), events, opt, samples);
      last_draw = now;
    }
  }
  return anything ? kExitOk : kExitRuntime;
}

}  // namespace

void add_monitor_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MonitorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "monitor", "Subscribe to a robot's DDS telemetry from any machine on the network");
  cmd->add_option("--domain", opt->domain, "DDS domain id")->check(CLI::Range(0, 232));
  cmd->add_option("--robot", opt->robot, "Show only this robot id");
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
