#include "ddmr/telemetry/fleet_table.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace ddmr::telemetry {
namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    out.push_back(l);
  }
  return out;
}

TEST(FleetTable, OneLinePerRobotWithStateErrorLinkP99AndLastSeen) {
  FleetRoster roster(3'000'000'000);
  RobotState a;
  a.robot_id("alpha");
  a.run_state(RUN_STATE_TRACKING);
  a.link_health(LINK_HEALTH_DEGRADED);
  a.e_m(0.0123456);
  roster.on_state(a, 1'000'000'000);
  LoopStats l;
  l.robot_id("alpha");
  l.wake_p99_us(87.4);
  roster.on_stats(l, 1'000'000'000);
  RobotState b;
  b.robot_id("bravo");
  b.run_state(RUN_STATE_STOPPED);
  roster.on_state(b, 1'000'000'000);
  Event e;
  e.robot_id("charlie");  // heard of, no state yet
  roster.on_event(e, 2'000'000'000);

  const auto out = lines(format_fleet_table(roster, 2'500'000'000));
  ASSERT_EQ(out.size(), 4u);
  EXPECT_NE(out[0].find("robot"), std::string::npos);
  EXPECT_NE(out[0].find("wake p99 us"), std::string::npos);
  EXPECT_EQ(out[1].rfind("alpha ", 0), 0u);
  for (const char* want : {"tracking", "12.346", "degraded", " 87 ", "1.5 s ago"}) {
    EXPECT_NE(out[1].find(want), std::string::npos) << want << " in: " << out[1];
  }
  EXPECT_EQ(out[2].rfind("bravo ", 0), 0u);
  EXPECT_NE(out[2].find("gone (stopped)"), std::string::npos) << out[2];
  EXPECT_EQ(out[3].rfind("charlie ", 0), 0u);
  EXPECT_NE(out[3].find("0.5 s ago"), std::string::npos) << out[3];
}

// An id from the network is printed, never obeyed: no byte of it reaches the terminal as a
// control character (an escape sequence could clear the screen or rewrite other lines). It
// is written by the one rule (ddmr/text/untrusted_text.hpp) and cut to its column.
TEST(FleetTable, AnIdWithControlCharactersIsPrintedHarmlessly) {
  FleetRoster roster(3'000'000'000);
  RobotState a;
  a.robot_id("evil\x1b[2J\x07id");
  roster.on_state(a, 1'000'000'000);
  RobotState b;
  b.robot_id("\x1b]0;title\x07\x1b[2K\r" + std::string(4096, 'x') + "\n");
  b.run_state(RUN_STATE_TRACKING);
  roster.on_state(b, 1'000'000'000);
  const std::string out = format_fleet_table(roster, 1'000'000'000);
  for (const char c : out) {
    EXPECT_TRUE(c == '\n' ||
                (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f))
        << "control byte " << static_cast<int>(c);
  }
  const auto rows = lines(out);
  ASSERT_EQ(rows.size(), 3u) << out;  // a header and one line per robot, whatever the ids
  EXPECT_EQ(rows[1].rfind("\\x1b]0;title\\x07... ", 0), 0u) << rows[1];
  EXPECT_EQ(rows[1].substr(20, 10), " tracking ") << rows[1];  // the columns stay in place
  EXPECT_EQ(rows[2].rfind("evil\\x1b[2J\\x07id ", 0), 0u) << rows[2];
}

}  // namespace
}  // namespace ddmr::telemetry
