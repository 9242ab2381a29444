#include "ddmr/web/foxglove_queue.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ddmr::web {
namespace {

SharedMessage msg(const std::string& s) {
  return std::make_shared<const std::string>(s);
}

std::string next(FoxgloveQueue& q, bool text) {
  const auto f = q.pop();
  if (!f)
    return "(empty)";
  EXPECT_EQ(f->text, text) << *f->bytes;
  return *f->bytes;
}

TEST(FoxgloveQueue, ControlAndDataLeaveInTheOrderTheyCame) {
  FoxgloveQueue q(4, 4);
  q.push_data(msg("d1"));
  ASSERT_TRUE(q.push_control(msg("unadvertise")));
  q.push_data(msg("d2"));
  EXPECT_EQ(next(q, false), "d1");
  EXPECT_EQ(next(q, true), "unadvertise");
  EXPECT_EQ(next(q, false), "d2");
  EXPECT_FALSE(q.pop());
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(FoxgloveQueue, WhenFullTheOldestDataIsDroppedAndCountedNeverControl) {
  FoxgloveQueue q(2, 8);
  ASSERT_TRUE(q.push_control(msg("info")));
  q.push_data(msg("d1"));
  ASSERT_TRUE(q.push_control(msg("advertise")));
  q.push_data(msg("d2"));
  q.push_data(msg("d3"));  // drops d1
  q.push_data(msg("d4"));  // drops d2
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(next(q, true), "info");
  EXPECT_EQ(next(q, true), "advertise");
  EXPECT_EQ(next(q, false), "d3");
  EXPECT_EQ(next(q, false), "d4");
}

TEST(FoxgloveQueue, ControlPastItsCapacityIsRefused) {
  FoxgloveQueue q(2, 2);
  EXPECT_TRUE(q.push_control(msg("a")));
  EXPECT_TRUE(q.push_control(msg("b")));
  EXPECT_FALSE(q.push_control(msg("c")));
  EXPECT_EQ(next(q, true), "a");
  EXPECT_TRUE(q.push_control(msg("c")));
  EXPECT_THROW(FoxgloveQueue(0, 1), std::invalid_argument);
  EXPECT_THROW(FoxgloveQueue(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ddmr::web
