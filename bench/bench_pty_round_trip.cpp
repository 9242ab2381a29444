// The floor of "sensor report out -> command in" through the serial HAL on a pty: the same
// two hops with nothing of ddmr's in between. A board thread (SCHED_FIFO 60, as
// ddmr-arduino-emulator) writes a real SENSOR_REPORT frame to the pty's master and blocks on
// it; a host thread (SCHED_FIFO 70, as ddmr's I/O thread) blocks in hal::SerialPort's read on
// the slave (the real termios code, raw mode), and writes a real WHEEL_COMMAND frame back;
// the board thread stamps its arrival. With --via-control the host thread hands the report
// to a third thread (SCHED_FIFO 80 on CPU 1, as the control thread) through an SpscQueue and
// an rt::WakeSignal and waits for its answer, as the sensor-released cycle does: the
// structure of ddmr's path with no protocol, estimate or controller in it.
// Usage: bench_pty_round_trip [--rate-hz N] [--samples N] [--via-control] [--json FILE]

#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "ddmr/hal/serial_port.hpp"
#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"
#include "ddmr/rt/monotonic_clock.hpp"
#include "ddmr/rt/process_setup.hpp"
#include "ddmr/rt/rt_thread.hpp"
#include "ddmr/rt/spsc_queue.hpp"
#include "ddmr/rt/wake_signal.hpp"
#include "pty_device.hpp"

namespace {

using namespace ddmr;

/// Reads until `n` bytes arrived (or the deadline); false on timeout or error.
bool read_exactly(int fd, std::uint8_t* buf, std::size_t n, std::int64_t deadline_ns) {
  std::size_t got = 0;
  while (got < n) {
    const std::int64_t left = deadline_ns - rt::monotonic_ns();
    if (left <= 0) {
      return false;
    }
    pollfd p{fd, POLLIN, 0};
    const timespec t{static_cast<time_t>(left / 1'000'000'000),
                     static_cast<long>(left % 1'000'000'000)};
    if (ppoll(&p, 1, &t, nullptr) < 0) {
      return false;
    }
    const ssize_t r = read(fd, buf + got, n - got);
    if (r > 0) {
      got += static_cast<std::size_t>(r);
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double rate_hz = 1000;
  std::size_t samples = 5000;
  bool via_control = false;
  std::string json, label;
  CLI::App app{
      "Round trip of a sensor report and a command through a pty (the serial HAL's floor)"};
  app.add_option("--rate-hz", rate_hz, "Reports per second")->check(CLI::PositiveNumber);
  app.add_option("--samples", samples);
  app.add_flag("--via-control", via_control,
               "Hand each report to a control thread (futex wake-up) and wait for its answer");
  app.add_option("--json", json);
  app.add_option("--label", label);
  CLI11_PARSE(app, argc, argv);

  std::uint8_t report[protocol::kMaxWireFrame];
  std::uint8_t command[protocol::kMaxWireFrame];
  std::uint8_t payload[protocol::kMaxPayload];
  protocol::SensorReportMsg r{123456, 70000, 71000, -1234567, 2345, protocol::kStatImuValid, 77, 9};
  const std::size_t report_bytes =
      protocol::encode_frame(protocol::kMsgSensorReport, 1, payload,
                             protocol::pack_sensor_report(r, payload), report, sizeof report);
  protocol::WheelCommandMsg c{5000, -4200};
  const std::size_t command_bytes =
      protocol::encode_frame(protocol::kMsgWheelCommand, 1, payload,
                             protocol::pack_wheel_command(c, payload), command, sizeof command);

  char dir_template[] = "/tmp/ddmr-pty-bench-XXXXXX";
  if (mkdtemp(dir_template) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  const std::string link = std::string(dir_template) + "/ttyACM0";
  tools::PtyDevice pty;
  if (!pty.create(link, "bench_pty_round_trip")) {
    return 1;
  }
  hal::SerialPort port;
  std::string error;
  if (!port.open(link, 115200, error)) {
    std::fprintf(stderr, "bench_pty_round_trip: %s\n", error.c_str());
    return 1;
  }
  rt::ProcessSetup process({true, false});

  std::atomic<bool> stop{false};
  rt::WakeSignal release;
  rt::SpscQueue<int> to_control(16);
  rt::SpscQueue<int> from_control(16);
  std::vector<double> round_trip_us;
  round_trip_us.reserve(samples);
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);

  rt::ThreadSpec control_spec;
  control_spec.name = "bench-control";
  control_spec.policy = rt::SchedPolicy::kFifo;
  control_spec.priority = 80;
  control_spec.cpu = 1;
  std::unique_ptr<rt::RtThread> control;
  if (via_control) {
    control = std::make_unique<rt::RtThread>(
        control_spec,
        [&] {
          while (!stop.load(std::memory_order_relaxed)) {
            const std::uint32_t seen = release.generation();
            int v = 0;
            if (to_control.try_pop(v)) {
              (void)from_control.try_push(v);
              continue;
            }
            (void)release.wait_until(seen, rt::monotonic_ns() + 100'000'000);
          }
        },
        false);
  }
  rt::ThreadSpec host_spec;
  host_spec.name = "bench-io";
  host_spec.policy = rt::SchedPolicy::kFifo;
  host_spec.priority = 70;
  rt::RtThread host(
      host_spec,
      [&] {
        std::uint8_t buf[256];
        std::size_t have = 0;
        while (!stop.load(std::memory_order_relaxed)) {
          const ssize_t n = port.read_some(buf + have, sizeof buf - have, 100'000'000);
          if (n < 0) {
            return;
          }
          have += static_cast<std::size_t>(n);
          if (have < report_bytes) {
            continue;
          }
          have = 0;
          if (via_control) {
            (void)to_control.try_push(1);
            release.notify(rt::monotonic_ns());
            int v = 0;
            const std::int64_t deadline = rt::monotonic_ns() + 500'000;
            while (!from_control.try_pop(v) && rt::monotonic_ns() < deadline) {
            }
          }
          (void)port.write_all(command, command_bytes, 5'000'000);
        }
      },
      false);
  rt::ThreadSpec board_spec;
  board_spec.name = "bench-board";
  board_spec.policy = rt::SchedPolicy::kFifo;
  board_spec.priority = 60;
  std::size_t lost = 0;
  rt::RtThread board(
      board_spec,
      [&] {
        std::int64_t next = rt::monotonic_ns() + period_ns;
        std::uint8_t in[protocol::kMaxWireFrame];
        for (std::size_t k = 0; k < samples + 50; ++k) {
          rt::sleep_until_ns(next);
          next += period_ns;
          const std::int64_t sent = rt::monotonic_ns();
          if (write(pty.fd(), report, report_bytes) != static_cast<ssize_t>(report_bytes)) {
            ++lost;
            continue;
          }
          // A late answer is waited for (and counted in the tail), up to 100 ms.
          if (!read_exactly(pty.fd(), in, command_bytes, sent + 100'000'000)) {
            ++lost;
            continue;
          }
          next = std::max(next, rt::monotonic_ns());
          if (k >= 50) {  // the first 50 are the warm-up
            round_trip_us.push_back(static_cast<double>(rt::monotonic_ns() - sent) / 1e3);
          }
        }
      },
      false);
  board.join();
  stop.store(true);
  release.notify(0);
  host.join();
  if (control) {
    control->join();
  }
  port.close();
  pty.destroy();
  rmdir(dir_template);

  if (label.empty()) {
    label = via_control ? "pty round trip via a control thread" : "pty round trip";
  }
  const auto s = bench::stats_of(label + " @ " + std::to_string(static_cast<int>(rate_hz)) + " Hz",
                                 round_trip_us);
  bench::print_row(s);
  std::printf("  (%zu-byte report, %zu-byte command; %zu lost; host thread %s)\n", report_bytes,
              command_bytes, lost, host.report().realtime ? "SCHED_FIFO" : "normal priority");
  bench::write_json(json, {bench::json_of(s, "us")});
  return 0;
}
