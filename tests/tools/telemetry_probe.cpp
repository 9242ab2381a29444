// ddmr-telemetry-probe: publishes known telemetry through ddmr's own DDS publisher, for the
// multi-process tests: state sample k has x = 0.001 k, y = -0.002 k, theta = 0.0001 k,
// kp = k, on robot --robot, at 50 Hz for --duration-s, after --events start events (their
// texts "--event-text N", "probe event N" by default).

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "ddmr/telemetry/dds_telemetry.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  ddmr::telemetry::DdsConfig config;
  double duration_s = 10.0;
  int events = 0;
  std::string event_text = "probe event";
  CLI::App app{"ddmr-telemetry-probe: publish known telemetry samples"};
  app.add_option("--domain", config.domain_id)->required();
  app.add_option("--robot", config.robot_id)->required();
  app.add_option("--duration-s", duration_s);
  app.add_option("--events", events, "Publish this many events first");
  app.add_option("--event-text", event_text, "Their text, before their number");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  ddmr::telemetry::DdsTelemetry dds(config);
  for (int i = 1; i <= events; ++i) {
    dds.on_event(i == 1 ? ddmr::runtime::EventKind::kStart : ddmr::runtime::EventKind::kLinkLost,
                 event_text + " " + std::to_string(i));
  }
  if (events > 0) {
    std::printf("probe %s: %d events sent\n", config.robot_id.c_str(), events);
    std::fflush(stdout);  // a test waits for this line before a late monitor joins
  }
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; !g_stop; ++k) {
    if (std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration_s)) {
      break;
    }
    ddmr::runtime::StateSample s;
    s.cycle = k;
    s.record.t_s = 0.02 * static_cast<double>(k);
    s.record.estimate = {0.001 * static_cast<double>(k), -0.002 * static_cast<double>(k),
                         0.0001 * static_cast<double>(k)};
    s.record.gains = {static_cast<double>(k), 2.0, 3.0};
    dds.on_state(s, 0.5);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("probe %s: wrote %llu, dropped %llu\n", config.robot_id.c_str(),
              static_cast<unsigned long long>(dds.written()),
              static_cast<unsigned long long>(dds.dropped()));
  return 0;
}
