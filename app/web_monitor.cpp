#include "web_monitor.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ddmr/telemetry/dds_monitor.hpp"
#include "ddmr/telemetry/fleet_roster.hpp"
#include "ddmr/text/untrusted_text.hpp"
#include "ddmr/web/json_messages.hpp"
#include "ddmr/web/listen_address.hpp"
#include "ddmr/web/trace_history.hpp"
#include "ddmr/web/web_server.hpp"
#include "exit_codes.hpp"
#include "foxglove_monitor.hpp"

namespace ddmr::app {
namespace {

std::atomic<bool> g_web_interrupted{false};
extern "C" void on_web_monitor_signal(int) {
  g_web_interrupted.store(true);
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::uint64_t realtime_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

// What the page is told: the fleet and each robot's trace so far.
struct WebFleet {
  telemetry::FleetRoster roster;
  std::map<std::string, web::TraceHistory, std::less<>> histories;
};

// [ADDR:]PORT of `option`; throws std::invalid_argument, naming the option, when malformed.
web::ListenAddress listen_address(const char* option, const std::string& listen) {
  try {
    return web::parse_listen_address(listen);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(option) + ": " + e.what());
  }
}

// The servers asked for; each empty when not. Prints why one could not start.
struct Servers {
  std::optional<web::WebServer> web;
  std::optional<FoxgloveMonitor> foxglove;
};
bool start_servers(const WebMonitorOptions& opt, Servers& servers) {
  web::WebServerConfig wc;
  web::FoxgloveServerConfig fc;
  if (!opt.listen.empty())
    wc.listen = listen_address("--web", opt.listen);
  if (!opt.foxglove.empty()) {
    fc.listen = listen_address("--foxglove", opt.foxglove);
    fc.allowed_origins = opt.foxglove_origins;
  }
  const char* which = "--foxglove";
  try {
    if (!opt.foxglove.empty())
      servers.foxglove.emplace(fc);
    which = "--web";
    if (!opt.listen.empty())
      servers.web.emplace(wc, web::monitor_assets());
  } catch (const web::WebError& e) {
    std::cerr << "ddmr monitor: " << which << ": " << escaped_text(e.what()) << "\n";
    return false;
  }
  return true;
}

// The roster message as of now_ns (what /api/robots serves and the pages get).
std::string roster_now(const WebFleet& fleet, std::int64_t now_ns, int domain_id,
                       const web::WebServer& server) {
  return web::roster_message(fleet.roster, now_ns, domain_id, server.stats());
}

// Takes every sample waiting into the fleet, and hands each to the servers: broadcast to the
// pages, published on the robot's Foxglove channels.
void forward_samples(telemetry::DdsMonitor& monitor, std::int64_t now_ns, WebFleet& fleet,
                     Servers& servers) {
  const std::uint64_t wall_ns = realtime_ns();
  while (auto e = monitor.take_event()) {
    fleet.roster.on_event(*e, now_ns);
    if (servers.web)
      servers.web->broadcast(web::event_message(*e));
    if (servers.foxglove)
      servers.foxglove->on_event(*e, fleet.roster, wall_ns);
  }
  while (auto l = monitor.take_stats()) {
    fleet.roster.on_stats(*l, now_ns);
    if (servers.web)
      servers.web->broadcast(web::stats_message(*l));
    if (servers.foxglove)
      servers.foxglove->on_stats(*l, fleet.roster, wall_ns);
  }
  while (auto s = monitor.take_state()) {
    fleet.roster.on_state(*s, now_ns);
    if (servers.web) {
      fleet.histories.try_emplace(s->robot_id()).first->second.add(*s);
      servers.web->broadcast(web::state_message(*s));
    }
    if (servers.foxglove)
      servers.foxglove->on_state(*s, fleet.roster, wall_ns);
  }
}

// A new page gets the fleet and each robot's trace so far, then the live samples.
void welcome_new_clients(const WebFleet& fleet, std::int64_t now_ns, int domain_id,
                         web::WebServer& server) {
  for (const std::uint64_t client : server.take_new_clients()) {
    std::vector<std::string> first{roster_now(fleet, now_ns, domain_id, server)};
    for (const telemetry::RosterEntry& r : fleet.roster.robots()) {
      if (const auto h = fleet.histories.find(r.robot_id); h != fleet.histories.end()) {
        first.push_back(web::history_message(r.robot_id, h->second));
      }
      if (r.state) {
        first.push_back(web::latest_state_message(*r.state));
      }
      if (r.stats) {
        first.push_back(web::stats_message(*r.stats));
      }
      if (r.last_event) {
        first.push_back(web::event_message(*r.last_event));
      }
    }
    server.welcome(client, first);
  }
}

void print_stats(const char* which, const web::WebServerStats& st) {
  std::fprintf(stderr, "ddmr monitor: %s: %llu messages sent, %llu dropped, %llu clients closed\n",
               which, static_cast<unsigned long long>(st.sent),
               static_cast<unsigned long long>(st.dropped),
               static_cast<unsigned long long>(st.closed));
}

void print_urls(const WebMonitorOptions& opt, const Servers& servers) {
  const std::string where = std::string(" (DDS domain ") + std::to_string(opt.dds.domain_id) +
                            (opt.robot.empty() ? "" : ", robot " + text::escaped(opt.robot)) + ")";
  if (servers.foxglove)
    std::printf("ddmr monitor: foxglove %s%s\n", servers.foxglove->url().c_str(), where.c_str());
  if (servers.web)
    std::printf("ddmr monitor: serving %s%s\n", servers.web->url().c_str(), where.c_str());
  std::fflush(stdout);
}

}  // namespace

int run_web_monitor(const WebMonitorOptions& opt) {
  Servers servers;
  if (!start_servers(opt, servers))
    return kExitRuntime;
  telemetry::DdsMonitor monitor(opt.dds, opt.robot, [](const std::string& line) {
    std::fprintf(stderr, "ddmr monitor: %s\n", line.c_str());  // escaped by the boundary
  });
  std::signal(SIGINT, on_web_monitor_signal);
  std::signal(SIGTERM, on_web_monitor_signal);
  print_urls(opt, servers);

  WebFleet fleet;
  if (servers.web)
    servers.web->set_json("/api/robots",
                          roster_now(fleet, steady_ns(), opt.dds.domain_id, *servers.web));
  std::int64_t last_roster = 0;
  constexpr std::int64_t kRosterPeriodNs = 500'000'000;
  while (!g_web_interrupted.load()) {
    (void)monitor.wait(100);
    const std::int64_t now = steady_ns();
    forward_samples(monitor, now, fleet, servers);
    if (servers.web)
      welcome_new_clients(fleet, now, opt.dds.domain_id, *servers.web);
    if (now - last_roster >= kRosterPeriodNs) {
      last_roster = now;
      (void)fleet.roster.expire(now);
      if (servers.web) {
        std::string m = roster_now(fleet, now, opt.dds.domain_id, *servers.web);
        servers.web->set_json("/api/robots", m);
        servers.web->broadcast(std::move(m));
      }
    }
    if (servers.foxglove)
      servers.foxglove->sync(fleet.roster, realtime_ns());
  }
  if (servers.web)
    print_stats("web", servers.web->stats());
  if (servers.foxglove)
    print_stats("foxglove", servers.foxglove->stats());
  return kExitOk;
}

}  // namespace ddmr::app
