#include "ddmr/runtime/io_worker.hpp"

#include <gtest/gtest.h>

#include <thread>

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

}  // namespace
}  // namespace ddmr::runtime
