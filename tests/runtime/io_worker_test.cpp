#include "ddmr/runtime/io_worker.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "ddmr/hal/fake_link.hpp"

namespace ddmr::runtime {
namespace {

TEST(IoWorker, MovesFramesInAndCommandsOutThenZeroes) {
  hal::FakeLink link;
  std::string error;
  ASSERT_TRUE(link.open(error));
  for (std::uint32_t i = 1; i <= 3; ++i) {
    hal::SensorFrame f;
    f.sequence = i;
    hal::GroundTruth truth;  // the second frame comes with a simulated board's truth
    truth.valid = i == 2;
    truth.sequence = i;
    truth.pose.x_m = 0.5;
    link.push_frame(f, truth);
  }
  rt::SpscQueue<SensorSample> sensors(8);
  rt::SpscQueue<hal::WheelCommand> commands(8);
  hal::WheelCommand c;
  c.sequence = 7;
  c.left_rad_s = 1.5;
  ASSERT_TRUE(commands.try_push(c));
  IoWorker io(link, sensors, commands);
  std::atomic<bool> stop{false};
  std::thread t([&] { io.run(stop); });
  // Wait on the condition, with a deadline generous enough for qemu on a loaded machine.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (io.frames() < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::yield();
  }
  stop = true;
  t.join();

  SensorSample sample;
  std::vector<std::uint32_t> seen;
  std::vector<bool> with_truth;
  while (sensors.try_pop(sample)) {
    seen.push_back(sample.frame.sequence);
    EXPECT_GT(sample.frame.host_receive_ns, 0);
    with_truth.push_back(sample.truth.valid);
    if (sample.truth.valid) {
      EXPECT_EQ(sample.truth.sequence, sample.frame.sequence);
      EXPECT_EQ(sample.truth.pose.x_m, 0.5);
    }
  }
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{1, 2, 3}));
  // The truth travels beside its own frame only, never left over onto the next.
  EXPECT_EQ(with_truth, (std::vector<bool>{false, true, false}));
  ASSERT_EQ(link.commands().size(), 2u);
  EXPECT_EQ(link.commands()[0].left_rad_s, 1.5);
  EXPECT_EQ(link.commands()[1].left_rad_s, 0.0);  // the final zero
  EXPECT_EQ(link.commands()[1].sequence, 8u);
  EXPECT_EQ(io.frames(), 3u);
}

// run.cycle: sensor. Each frame pushed is followed by a notify, and the command the control
// thread pushes back is sent before the link is read again (the wait for it here is long,
// so that the order does not depend on the machine's load).
TEST(IoWorker, WithAReleaseSignalEachFrameWakesTheControlThreadAndItsCommandGoesOutAtOnce) {
  hal::FakeLink link;
  std::string error;
  ASSERT_TRUE(link.open(error));
  for (std::uint32_t i = 1; i <= 3; ++i) {
    hal::SensorFrame f;
    f.sequence = i;
    link.push_frame(f);
  }
  rt::SpscQueue<SensorSample> sensors(8);
  rt::SpscQueue<hal::WheelCommand> commands(8);
  rt::WakeSignal release;
  IoWorkerConfig config;
  config.release = &release;
  config.command_wait_ns = 600'000'000'000;  // ten minutes: the command always comes first
  rt::LatencyHistogram report_to_command(100'000);
  config.report_to_command = &report_to_command;
  IoWorker io(link, sensors, commands, nullptr, nullptr, config);
  std::atomic<bool> stop{false};
  std::thread t([&] { io.run(stop); });
  // The control thread's side: woken by each notify, one command per frame.
  std::vector<std::uint32_t> frames_seen;
  const std::int64_t deadline = rt::monotonic_ns() + 60'000'000'000;
  while (frames_seen.size() < 3 && rt::monotonic_ns() < deadline) {
    const std::uint32_t seen = release.generation();
    SensorSample s;
    if (sensors.try_pop(s)) {
      frames_seen.push_back(s.frame.sequence);
      hal::WheelCommand c;
      c.sequence = s.frame.sequence;
      c.left_rad_s = 0.1 * s.frame.sequence;
      c.sensor_receive_ns = s.frame.host_receive_ns;
      ASSERT_TRUE(commands.try_push(c));
      continue;
    }
    (void)release.wait_until(seen, deadline);
  }
  // The third command is out once the worker reads again (it was written while it waited).
  while (link.reads() < 4 && rt::monotonic_ns() < deadline) {
    std::this_thread::yield();
  }
  stop = true;
  t.join();
  EXPECT_EQ(frames_seen, (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(release.generation(), 3u);    // one notify per frame
  ASSERT_EQ(link.commands().size(), 4u);  // three and the final zero
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(link.commands()[i].sequence, i + 1);
    // Frame i + 1 was read by read_sensor call i + 1; its command went out before the next.
    EXPECT_EQ(link.reads_before_command()[i], i + 1) << "command " << i + 1;
  }
  // Report -> command recorded once per report answered; the final zero answers none.
  EXPECT_EQ(report_to_command.count(), 3u);
}

}  // namespace
}  // namespace ddmr::runtime
