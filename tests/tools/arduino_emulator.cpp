// ddmr-arduino-emulator: the firmware side of docs/protocol.md on a pseudo-terminal, with
// the realistic plant behind it, so that the host's real termios code runs against a tty.
// It behaves as the Mega does: a reset (and ~1 s of bootloader) each time the port is
// opened, HELLO at boot and on request, 100 Hz sensor reports, a 200 ms command watchdog.
// Faults can be injected: byte corruption, drops, insertions, garbage bursts, report
// stalls, and disconnects (the device node disappears and comes back).

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <stdlib.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "ddmr/plant/realistic_plant.hpp"
#include "ddmr/protocol/frame.hpp"
#include "ddmr/protocol/messages.hpp"
#include "ddmr/rt/monotonic_clock.hpp"
#include "support/pty_device.hpp"

namespace {

using namespace ddmr;
using namespace ddmr::protocol;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}

struct Options {
  std::string link;
  int protocol_version = kProtocolVersion;
  double report_rate_hz = 100.0;
  double boot_s = 1.0;
  bool no_reset_on_open = false;
  double corrupt = 0.0, drop = 0.0, insert = 0.0;
  double garbage_every_s = 0.0;
  int garbage_bytes = 1024;
  std::vector<double> stall_at;
  double stall_for_s = 1.0;
  std::vector<double> disconnect_at;
  double disconnect_for_s = 0.5;
  int disconnect_cycles = 0;  ///< repeat: disconnect every disconnect_period_s
  double disconnect_period_s = 1.0;
  double duration_s = 0.0;
  std::string command_log;
  std::string truth_out;
  std::string latency_log;
  std::uint64_t seed = 1;
};

class Emulator {
 public:
  explicit Emulator(const Options& o)
      : opt_(o), rng_(o.seed), plant_({0.0475, 0.3}, plant_params(o.seed)) {
    if (!opt_.command_log.empty()) {
      log_.open(opt_.command_log);
      log_ << "t,seq,left_rad_s,right_rad_s\n";
    }
    if (!opt_.latency_log.empty()) {
      latency_.open(opt_.latency_log);
    }
  }

  int run() {
    if (!pty_.create(opt_.link, "ddmr-arduino-emulator")) {
      return 1;
    }
    std::fprintf(stderr, "ddmr-arduino-emulator: listening on %s\n", opt_.link.c_str());
    start_ns_ = rt::monotonic_ns();
    std::int64_t next = start_ns_;
    std::int64_t next_report = start_ns_;
    std::int64_t next_garbage = start_ns_ + static_cast<std::int64_t>(opt_.garbage_every_s * 1e9);
    const auto report_period = static_cast<std::int64_t>(1e9 / opt_.report_rate_hz);
    std::size_t stall_index = 0;
    std::size_t disconnect_index = 0;
    int cycles_done = 0;
    while (!g_stop) {
      next += 1'000'000;
      rt::sleep_until_ns(next);
      const std::int64_t now = rt::monotonic_ns();
      const double t = static_cast<double>(now - start_ns_) * 1e-9;
      if (opt_.duration_s > 0.0 && t >= opt_.duration_s) {
        break;
      }
      // Scheduled disconnects: the device node goes away and comes back.
      const bool planned =
          disconnect_index < opt_.disconnect_at.size() && t >= opt_.disconnect_at[disconnect_index];
      const bool cyclic = cycles_done < opt_.disconnect_cycles && connected_ &&
                          t >= last_connect_s_ + opt_.disconnect_period_s;
      if (planned || cyclic) {
        if (planned)
          ++disconnect_index;
        if (cyclic)
          ++cycles_done;
        std::fprintf(stderr, "ddmr-arduino-emulator: %.3f s: unplugged\n", t);
        pty_.destroy();
        connected_ = false;
        rt::sleep_until_ns(now + static_cast<std::int64_t>(opt_.disconnect_for_s * 1e9));
        if (!pty_.create(opt_.link, "ddmr-arduino-emulator")) {
          return 1;
        }
        std::fprintf(stderr, "ddmr-arduino-emulator: replugged\n");
        next = rt::monotonic_ns();
        continue;
      }
      const bool connected = pty_.connected();
      if (connected && !connected_) {
        on_open(now, t);
      }
      connected_ = connected;
      read_host(now, t);
      // The command watchdog, as the firmware's.
      kinematics::WheelSpeeds applied = command_;
      if (!have_command_ || now - last_command_ns_ > 200'000'000) {
        applied = {};
      }
      plant_.step(applied, 0.001);
      if (!connected_) {
        continue;
      }
      if (now >= boot_until_ns_ && !hello_sent_) {
        send_hello();
        hello_sent_ = true;
      }
      if (stall_index < opt_.stall_at.size() && t >= opt_.stall_at[stall_index]) {
        stall_until_ns_ = now + static_cast<std::int64_t>(opt_.stall_for_s * 1e9);
        std::fprintf(stderr, "ddmr-arduino-emulator: %.3f s: stalling reports for %.3f s\n", t,
                     opt_.stall_for_s);
        ++stall_index;
      }
      if (now >= next_report) {
        next_report += report_period;
        if (now >= boot_until_ns_ && now >= stall_until_ns_) {
          send_report(now, !have_command_ || now - last_command_ns_ > 200'000'000);
        }
      }
      if (opt_.garbage_every_s > 0.0 && now >= next_garbage) {
        next_garbage += static_cast<std::int64_t>(opt_.garbage_every_s * 1e9);
        std::vector<std::uint8_t> junk(static_cast<std::size_t>(opt_.garbage_bytes));
        for (auto& b : junk)
          b = static_cast<std::uint8_t>(rng_());
        write_raw(junk.data(), junk.size());
      }
    }
    write_truth();
    pty_.destroy();
    return 0;
  }

 private:
  static plant::RealisticPlantParams plant_params(std::uint64_t seed) {
    plant::RealisticPlantParams p;
    p.command_latency_steps = 0;
    p.seed = seed;
    return p;
  }

  void on_open(std::int64_t now, double t) {
    // Opening the port toggles DTR: the Mega resets and its bootloader runs first.
    const bool reset = !opt_.no_reset_on_open;
    std::fprintf(stderr, "ddmr-arduino-emulator: %.3f s: host opened the port%s\n", t,
                 reset ? " (board reset)" : "");
    last_connect_s_ = t;
    if (reset) {
      boot_until_ns_ = now + static_cast<std::int64_t>(opt_.boot_s * 1e9);
      base_left_ = plant_.read_sensors().left_counts;
      base_right_ = plant_.read_sensors().right_counts;
      tx_sequence_ = 0;
      have_command_ = false;
      command_ = {};
      boot_ns_ = boot_until_ns_;
      boot_plant_s_ = plant_.time_s() + opt_.boot_s;
      hello_sent_ = false;
    }
    decoder_.reset();
  }

  void read_host(std::int64_t now, double t) {
    std::uint8_t buf[512];
    for (;;) {
      const ssize_t n = read(pty_.fd(), buf, sizeof buf);
      if (n <= 0) {
        return;
      }
      if (now < boot_until_ns_) {
        continue;  // the bootloader ignores the application's bytes
      }
      for (ssize_t i = 0; i < n; ++i) {
        if (decoder_.feed(buf[i]) != kDecodeFrame) {
          continue;
        }
        const Frame& f = decoder_.frame();
        if (f.version != opt_.protocol_version) {
          continue;
        }
        if (f.type == kMsgHelloRequest) {
          send_hello();
        } else if (f.type == kMsgWheelCommand) {
          WheelCommandMsg c{};
          if (unpack_wheel_command(f.payload, f.length, &c)) {
            command_ = {c.left_mrad_s * 1e-3, c.right_mrad_s * 1e-3};
            last_command_seq_ = f.sequence;
            last_command_ns_ = now;
            have_command_ = true;
            if (latency_.is_open() && last_report_sent_ns_ != 0) {
              // The first command after a report is the one computed from it:
              // sensor frame out -> command frame in.
              latency_ << static_cast<double>(rt::monotonic_ns() - last_report_sent_ns_) / 1e3
                       << '\n';
              last_report_sent_ns_ = 0;
            }
            if (log_.is_open()) {
              log_ << t << ',' << f.sequence << ',' << command_.left_rad_s << ','
                   << command_.right_rad_s << '\n';
            }
          }
        }
      }
    }
  }

  void send(std::uint8_t type, const std::uint8_t* payload, std::uint8_t length) {
    std::uint8_t raw[kMaxWireFrame];
    // A firmware of another protocol version uses the same framing with its own byte 0.
    const std::size_t n = opt_.protocol_version == kProtocolVersion
                              ? encode_frame(type, tx_sequence_, payload, length, raw, sizeof raw)
                              : encode_foreign(type, payload, length, raw);
    ++tx_sequence_;
    // Fault injection on the wire.
    std::vector<std::uint8_t> wire;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t b = raw[i];
      const double r = u(rng_);
      if (r < opt_.drop) {
        continue;
      }
      if (r < opt_.drop + opt_.corrupt) {
        b = static_cast<std::uint8_t>(b ^ (1 + rng_() % 255));
      }
      wire.push_back(b);
      if (u(rng_) < opt_.insert) {
        wire.push_back(static_cast<std::uint8_t>(rng_()));
      }
    }
    write_raw(wire.data(), wire.size());
  }

  std::size_t encode_foreign(std::uint8_t type, const std::uint8_t* payload, std::uint8_t length,
                             std::uint8_t* out);

  void write_raw(const std::uint8_t* p, std::size_t n) {
    if (n > 0 && write(pty_.fd(), p, n) < 0) {
      // The host is not reading (or has gone): the bytes are lost, as on a real UART.
    }
  }

  void send_hello() {
    HelloMsg h{static_cast<std::uint8_t>(opt_.protocol_version),
               0,
               1,
               28000,
               kCapImu | kCapCommandWatchdog,
               static_cast<std::uint16_t>(opt_.report_rate_hz)};
    std::uint8_t p[kHelloBytes];
    send(kMsgHello, p, pack_hello(h, p));
  }

  void send_report(std::int64_t now, bool timed_out) {
    const plant::SensorReading s = plant_.read_sensors();
    SensorReportMsg r{};
    // The board's clock is the emulated physical time (the plant's), not the wall clock:
    // if this loop is descheduled and catches up, stamps and counts stay consistent.
    (void)now;
    r.mcu_time_us =
        static_cast<std::uint32_t>(std::llround((plant_.time_s() - boot_plant_s_) * 1e6));
    r.left_counts = static_cast<std::int32_t>(s.left_counts - base_left_);
    r.right_counts = static_cast<std::int32_t>(s.right_counts - base_right_);
    r.imu_yaw_urad = static_cast<std::int32_t>(std::lround(s.imu_yaw_rad * 1e6));
    r.imu_yaw_rate_urad_s = static_cast<std::int32_t>(std::lround(s.imu_yaw_rate_rad_s * 1e6));
    r.status = static_cast<std::uint16_t>(kStatImuValid | (timed_out ? kStatCommandTimeout : 0));
    r.last_command_seq = last_command_seq_;
    std::uint8_t p[kSensorReportBytes];
    send(kMsgSensorReport, p, pack_sensor_report(r, p));
    last_report_sent_ns_ = rt::monotonic_ns();
  }

  void write_truth() {
    if (opt_.truth_out.empty()) {
      return;
    }
    std::ofstream out(opt_.truth_out);
    const kinematics::Pose2 p = plant_.true_pose();
    out << "x_m,y_m,theta_rad\n" << p.x_m << ',' << p.y_m << ',' << p.theta_rad << '\n';
  }

  Options opt_;
  std::mt19937_64 rng_;
  plant::RealisticPlant plant_;
  testing::PtyDevice pty_;
  FrameDecoder decoder_;
  std::ofstream log_;
  std::ofstream latency_;
  std::int64_t last_report_sent_ns_ = 0;
  std::int64_t start_ns_ = 0;
  std::int64_t boot_until_ns_ = 0;
  std::int64_t boot_ns_ = 0;
  double boot_plant_s_ = 0.0;
  std::int64_t stall_until_ns_ = 0;
  std::int64_t last_command_ns_ = 0;
  bool have_command_ = false;
  bool connected_ = false;
  bool hello_sent_ = true;
  double last_connect_s_ = 0.0;
  kinematics::WheelSpeeds command_;
  std::uint16_t last_command_seq_ = 0;
  std::uint16_t tx_sequence_ = 0;
  std::int64_t base_left_ = 0;
  std::int64_t base_right_ = 0;
};

}  // namespace

// Frames with a foreign protocol version: the framing of frame.cpp with another byte 0.
#include "ddmr/protocol/cobs.hpp"
#include "ddmr/protocol/crc32.hpp"
std::size_t Emulator::encode_foreign(std::uint8_t type, const std::uint8_t* payload,
                                     std::uint8_t length, std::uint8_t* out) {
  std::uint8_t raw[kMaxRawFrame];
  raw[0] = static_cast<std::uint8_t>(opt_.protocol_version);
  raw[1] = type;
  put_u16(raw + 2, tx_sequence_);
  raw[4] = length;
  std::copy(payload, payload + length, raw + kHeaderBytes);
  const std::size_t body = kHeaderBytes + static_cast<std::size_t>(length);
  put_u32(raw + body, crc32(0, raw, body));
  const std::size_t n = cobs_encode(raw, body + kCrcBytes, out, kMaxWireFrame - 1);
  out[n] = 0;
  return n + 1;
}

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "ddmr-arduino-emulator: the wheel board's protocol on a pty, with the realistic plant"};
  app.add_option("--link", o.link, "Path of the symlink to the pty (the host's device)")
      ->required();
  app.add_option("--protocol-version", o.protocol_version, "Speak this protocol version");
  app.add_option("--report-rate-hz", o.report_rate_hz, "Sensor report rate");
  app.add_option("--boot-s", o.boot_s, "Bootloader time after a reset");
  app.add_flag("--no-reset-on-open", o.no_reset_on_open, "Do not reset when the port is opened");
  app.add_option("--corrupt", o.corrupt, "Probability of substituting each sent byte");
  app.add_option("--drop", o.drop, "Probability of dropping each sent byte");
  app.add_option("--insert", o.insert, "Probability of inserting a random byte after each");
  app.add_option("--garbage-every-s", o.garbage_every_s, "Send a garbage burst this often");
  app.add_option("--garbage-bytes", o.garbage_bytes, "Size of a garbage burst");
  app.add_option("--stall-at", o.stall_at, "Stop sending reports at these times (s)");
  app.add_option("--stall-for-s", o.stall_for_s, "Length of a stall");
  app.add_option("--disconnect-at", o.disconnect_at, "Unplug at these times (s)");
  app.add_option("--disconnect-for-s", o.disconnect_for_s, "How long the device is gone");
  app.add_option("--disconnect-cycles", o.disconnect_cycles, "Unplug this many times in a row");
  app.add_option("--disconnect-period-s", o.disconnect_period_s,
                 "Connected time before each cyclic unplug");
  app.add_option("--duration-s", o.duration_s, "Exit after this long (0: on SIGTERM/SIGINT)");
  app.add_option("--command-log", o.command_log, "CSV of every command received");
  app.add_option("--truth-out", o.truth_out, "Write the final true pose here on exit");
  app.add_option("--latency-log", o.latency_log,
                 "Per command: microseconds since the newest sensor report was sent");
  app.add_option("--seed", o.seed, "Plant and fault-injection seed");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  // The emulator stands in for a microcontroller, which no host load can starve: take a
  // real-time priority when permitted (as root), and run as is otherwise.
  sched_param param{};
  param.sched_priority = 60;
  (void)sched_setscheduler(0, SCHED_FIFO, &param);
  Emulator emulator(o);
  return emulator.run();
}
