#include "ddmr/hal_sim/simulated_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "ddmr/rt/monotonic_clock.hpp"

// The simulated board's command watchdog (docs/protocol.md): the wheels are commanded to
// zero when no command has arrived for 200 ms, so a host that stops stops the robot.
//
// The link advances its plant in absolute time, to the instant each report is taken, so a
// test thread that is late on a loaded machine still sees the physics of the times the
// commands were written. read_sensor blocks until each report is due: that is the
// simulated board's own pace, not a wait on a condition.

namespace ddmr::hal_sim {
namespace {

using hal::GroundTruth;
using hal::SensorFrame;
using hal::WheelCommand;

constexpr double kCommand = 5.0;              // rad/s on both wheels
constexpr std::int64_t kMs = 1'000'000;       // ns
constexpr std::int64_t kTimeout = 200 * kMs;  // the board's watchdog
// A bound on each phase's wall time, far above its ~0.8 s of reports.
constexpr auto kPhaseDeadline = std::chrono::seconds(20);

/// Ends the test executable when a test outlives `limit`: a read_sensor that never
/// returns would otherwise hang it (the loops' own deadlines cannot interrupt a call).
class HangGuard {
 public:
  explicit HangGuard(std::chrono::seconds limit)
      : thread_([this, limit] {
          std::unique_lock lock(mutex_);
          if (!done_cv_.wait_for(lock, limit, [this] { return done_; })) {
            std::fprintf(stderr, "FAIL: the test is still running after %lld s: hung\n",
                         static_cast<long long>(limit.count()));
            std::_Exit(1);
          }
        }) {}
  HangGuard(const HangGuard&) = delete;
  HangGuard& operator=(const HangGuard&) = delete;
  ~HangGuard() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    done_cv_.notify_one();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable done_cv_;
  bool done_ = false;
  std::thread thread_;  // last: it starts once the members it waits on exist
};

SimulatedLinkConfig board_config() {
  SimulatedLinkConfig c;
  c.plant = {};  // realistic plant: tau 50 ms, 40 rad/s^2, 10 rad/s
  c.plant.imu_yaw_noise_rad = 0.0;
  c.report_rate_hz = 100.0;
  c.link_latency_ns = 1 * kMs;
  c.command_timeout_ns = kTimeout;
  return c;
}

struct Sample {
  std::int64_t t_ns = 0;  ///< when the board took the report, from its start
  double left = 0.0;      ///< true wheel speeds
  double right = 0.0;
};

WheelCommand command(std::uint32_t sequence) {
  WheelCommand c;
  c.sequence = sequence;
  c.left_rad_s = kCommand;
  c.right_rad_s = kCommand;
  c.host_send_ns = rt::monotonic_ns();
  return c;
}

/// Reads reports until the board's clock passes `until_ns` (from its start); `each` is
/// called after every frame. Fails the test (and stops) past the wall-clock deadline.
template <typename Each>
std::vector<Sample> read_until(SimulatedLink& link, std::int64_t until_ns, Each each) {
  std::vector<Sample> samples;
  const auto deadline = std::chrono::steady_clock::now() + kPhaseDeadline;
  while (samples.empty() || samples.back().t_ns < until_ns) {
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "reports stopped at " << (samples.empty() ? 0 : samples.back().t_ns)
                    << " ns of board time";
      break;
    }
    SensorFrame f;
    if (!link.read_sensor(f, 1'000 * kMs)) {
      continue;
    }
    // The truth travels beside the frame, matched to it by sequence.
    GroundTruth truth;
    EXPECT_TRUE(link.read_ground_truth(truth));
    EXPECT_TRUE(truth.valid);
    EXPECT_EQ(truth.sequence, f.sequence);
    samples.push_back({static_cast<std::int64_t>(f.mcu_time_us) * 1000, truth.wheels.left_rad_s,
                       truth.wheels.right_rad_s});
    each();
  }
  return samples;
}

double peak(const std::vector<Sample>& s, std::int64_t from_ns, std::int64_t to_ns) {
  double p = 0.0;
  for (const Sample& x : s) {
    if (x.t_ns >= from_ns && x.t_ns <= to_ns) {
      p = std::max({p, std::abs(x.left), std::abs(x.right)});
    }
  }
  return p;
}

TEST(SimulatedLink, OneCommandSpinsTheWheelsThenTheWatchdogStopsThem) {
  const HangGuard guard(std::chrono::seconds(60));
  SimulatedLink link(board_config());
  std::string error;
  const std::int64_t before_open = rt::monotonic_ns();
  ASSERT_TRUE(link.open(error)) << error;
  ASSERT_TRUE(link.write_command(command(1)));
  // An upper bound on the command's arrival on the board's clock (from its start): the
  // test thread may have been late between open and write, or after the write.
  const std::int64_t arrives = rt::monotonic_ns() - before_open + 1 * kMs;

  const std::vector<Sample> s = read_until(link, arrives + 800 * kMs, [] {});
  ASSERT_FALSE(s.empty());

  // Spun up while the command held: the motors reach ~4.8 rad/s in 200 ms (40 rad/s^2
  // up to 3 rad/s, then the 50 ms time constant).
  EXPECT_GT(peak(s, 0, arrives + kTimeout), 4.5);
  // Braking after it: 40 rad/s^2 down to 2 rad/s (~70 ms), then the time constant. By
  // 200 ms after the expiry the wheels are below 0.5 rad/s, and back at rest at the end.
  EXPECT_LT(peak(s, arrives + kTimeout + 200 * kMs, arrives + 10'000 * kMs), 0.5);
  EXPECT_LT(std::abs(s.back().left), 0.01)
      << "at " << static_cast<double>(s.back().t_ns) * 1e-9 << " s";
  EXPECT_LT(std::abs(s.back().right), 0.01)
      << "at " << static_cast<double>(s.back().t_ns) * 1e-9 << " s";
  EXPECT_EQ(link.counters().commands_expired, 1u);
  EXPECT_EQ(link.counters().commands_sent, 1u);
  link.close();
}

TEST(SimulatedLink, ACommandRepeatedEvery50MsKeepsTheWheelsTurning) {
  const HangGuard guard(std::chrono::seconds(60));
  SimulatedLink link(board_config());
  std::string error;
  const std::int64_t before_open = rt::monotonic_ns();
  ASSERT_TRUE(link.open(error)) << error;
  std::uint32_t sequence = 1;
  ASSERT_TRUE(link.write_command(command(sequence)));
  std::int64_t last_write = rt::monotonic_ns();
  const std::int64_t arrives = last_write - before_open + 1 * kMs;
  std::int64_t max_gap = 0;

  const std::vector<Sample> s = read_until(link, arrives + 800 * kMs, [&] {
    const std::int64_t now = rt::monotonic_ns();
    if (now - last_write >= 50 * kMs) {
      EXPECT_TRUE(link.write_command(command(++sequence)));
      max_gap = std::max(max_gap, now - last_write);
      last_write = now;
    }
  });
  ASSERT_FALSE(s.empty());
  // The arrivals are as far apart as the writes (one fixed latency): under 200 ms apart
  // the watchdog must not fire. A test thread descheduled for longer on an overloaded
  // machine would have let it fire legitimately.
  if (max_gap >= kTimeout - 10 * kMs) {
    GTEST_SKIP() << "the test thread was " << max_gap / kMs
                 << " ms between two commands: the machine is too loaded";
  }
  EXPECT_EQ(link.counters().commands_expired, 0u) << "largest gap " << max_gap / kMs << " ms";
  EXPECT_GE(sequence, 10u);
  // Up to speed after ~0.25 s and held there: never dropped below 4.9 rad/s afterwards.
  double lowest = kCommand;
  for (const Sample& x : s) {
    if (x.t_ns >= arrives + 400 * kMs) {
      lowest = std::min({lowest, x.left, x.right});
    }
  }
  EXPECT_GT(lowest, 4.9);
  EXPECT_NEAR(s.back().left, kCommand, 0.05);
  EXPECT_NEAR(s.back().right, kCommand, 0.05);
  link.close();
}

}  // namespace
}  // namespace ddmr::hal_sim
