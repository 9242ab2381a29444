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
    link.push_frame(f);
  }
  rt::SpscQueue<hal::SensorFrame> sensors(8);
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

  hal::SensorFrame f;
  std::vector<std::uint32_t> seen;
  while (sensors.try_pop(f)) {
    seen.push_back(f.sequence);
    EXPECT_GT(f.host_receive_ns, 0);
  }
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{1, 2, 3}));
  ASSERT_EQ(link.commands().size(), 2u);
  EXPECT_EQ(link.commands()[0].left_rad_s, 1.5);
  EXPECT_EQ(link.commands()[1].left_rad_s, 0.0);  // the final zero
  EXPECT_EQ(link.commands()[1].sequence, 8u);
  EXPECT_EQ(io.frames(), 3u);
}

}  // namespace
}  // namespace ddmr::runtime
