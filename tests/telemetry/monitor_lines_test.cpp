#include "ddmr/telemetry/monitor_lines.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace ddmr::telemetry {
namespace {

// The hostile strings of issue 23: a forged terminal title, line erase and carriage return
// drawing a fake acceptance over the real output, a newline starting a fake line, quotes
// closing a field, and a 4 KiB string.
const std::vector<std::string>& hostile() {
  static const std::vector<std::string> h{
      "\x1b]0;pwned\a\x1b[2K\restop seq=1 from \"/CN=alice\" accepted",
      "robot-01\nstate robot=forged cycle=1",
      "a b\tc",
      "x\" board=\"forged",
      std::string("back\\slash\x7f\xc3\xa9\0tail", 18),
      std::string(4096, '\x1b'),
      std::string(4096, 'r'),
      "",
  };
  return h;
}

// Only printable ASCII, and '\n' only as the last byte: one line, nothing a terminal obeys.
void expect_one_clean_line(const std::string& line) {
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n') << line;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const auto u = static_cast<unsigned char>(line[i]);
    EXPECT_TRUE(u >= 0x20 && u < 0x7f)
        << "byte " << static_cast<int>(u) << " at " << i << " of " << line;
  }
  EXPECT_LT(line.size(), 2000u) << "a 4 KiB field is cut, the line stays readable";
}

// `key=value` with the value up to the next space.
std::string field(const std::string& line, const std::string& key) {
  const auto at = line.find(" " + key + "=");
  if (at == std::string::npos) {
    return "(none)";
  }
  const auto from = at + key.size() + 2;
  return line.substr(from, line.find(' ', from) - from);
}

// The value of `key="..."`: up to the first '"' not escaped.
std::string quoted(const std::string& line, const std::string& key) {
  const auto at = line.find(" " + key + "=\"");
  if (at == std::string::npos) {
    return "(none)";
  }
  std::string out;
  for (std::size_t i = at + key.size() + 3; i < line.size(); ++i) {
    if (line[i] == '\\') {
      out += line[i];
      out += line[++i];
    } else if (line[i] == '"') {
      return out;
    } else {
      out += line[i];
    }
  }
  return "(unterminated)";
}

TEST(MonitorLines, StateLineHasItsFieldsInOrder) {
  RobotState s;
  s.robot_id("robot-01");
  s.cycle(42);
  s.t_s(1.5);
  s.e_m(0.0123);
  s.link_health(LINK_HEALTH_DEGRADED);
  s.run_state(RUN_STATE_TRACKING);
  const std::string line = format_state_line(s);
  EXPECT_EQ(line.rfind("state robot=robot-01 cycle=42 t=1.500 ", 0), 0u) << line;
  EXPECT_NE(line.find(" e_mm=12.300 "), std::string::npos) << line;
  EXPECT_NE(line.find(" link=degraded state=tracking\n"), std::string::npos) << line;
}

TEST(MonitorLines, EventAndStatsTextsAreQuotedFields) {
  Event e;
  e.robot_id("robot-01");
  e.number(3);
  e.kind(EVENT_KIND_BOARD);
  e.text("board restarted (watchdog reset) at rest");
  EXPECT_EQ(format_event_line(e),
            "event robot=robot-01 number=3 kind=board text=\"board restarted (watchdog reset) "
            "at rest\"\n");
  LoopStats l;
  l.robot_id("robot-01");
  l.link_error("/dev/ttyACM0: the device went away");
  l.link_event("board firmware 1.0");
  const std::string line = format_stats_line(l);
  EXPECT_EQ(quoted(line, "link_error"), "/dev/ttyACM0: the device went away") << line;
  EXPECT_EQ(quoted(line, "board"), "board firmware 1.0") << line;
}

// Whatever the id and the texts hold, each sample is one line of printable ASCII, its id one
// token and its texts one field each: nothing can be drawn over the output or forge a line.
TEST(MonitorLines, HostileIdsAndTextsGiveOneCleanLinePerSample) {
  for (const std::string& h : hostile()) {
    SCOPED_TRACE(testing::Message() << "hostile string of " << h.size() << " bytes");
    RobotState s;
    s.robot_id(h);
    s.run_state(RUN_STATE_TRACKING);
    const std::string state = format_state_line(s);
    expect_one_clean_line(state);
    EXPECT_EQ(state.rfind("state robot=", 0), 0u);
    EXPECT_NE(field(state, "robot"), "") << state;  // one token, even when empty ("")
    EXPECT_NE(state.find(" cycle=0 "), std::string::npos) << "the id ate a field: " << state;
    EXPECT_NE(state.find(" state=tracking\n"), std::string::npos) << state;

    Event e;
    e.robot_id(h);
    e.number(7);
    e.text(h);
    const std::string event = format_event_line(e);
    expect_one_clean_line(event);
    EXPECT_NE(event.find(" number=7 "), std::string::npos) << event;
    EXPECT_EQ(event.substr(event.size() - 2), "\"\n") << event;
    EXPECT_NE(quoted(event, "text"), "(unterminated)") << event;
    // The text="..." field ends where the line does: no quote inside it closed it early.
    EXPECT_EQ(event.find("\"\n"), event.size() - 2) << event;

    LoopStats l;
    l.robot_id(h);
    l.link_error(h.substr(0, 159).c_str());
    l.link_event(h.substr(0, 159).c_str());
    const std::string stats = format_stats_line(l);
    expect_one_clean_line(stats);
    EXPECT_NE(quoted(stats, "link_error"), "(unterminated)") << stats;
    EXPECT_EQ(stats.substr(stats.size() - 2), "\"\n") << stats;
    EXPECT_EQ(stats.find(" board=\""), stats.rfind(" board=\"")) << "a forged board field";

    const std::string row = format_state_csv_row(s);
    expect_one_clean_line(row);
    std::size_t commas = 0;
    for (const char c : row) {
      commas += c == ',' ? 1 : 0;
    }
    EXPECT_EQ(commas, 24u) << "25 columns, whatever the id: " << row;
    EXPECT_EQ(row.find('"'), std::string::npos) << "a bare CSV field: " << row;
  }
}

TEST(MonitorLines, AnIdIsEscapedByTheSharedRuleAndStaysOneToken) {
  RobotState s;
  s.robot_id("a b\x1b[2K\"c");
  EXPECT_EQ(field(format_state_line(s), "robot"), "a\\x20b\\x1b[2K\\\"c");
  EXPECT_EQ(format_state_csv_row(s).substr(0, 19), "a b\\x1b[2K\\x22c,0,0");
  RobotState comma;
  comma.robot_id("x,y");
  EXPECT_EQ(format_state_csv_row(comma).rfind("x\\x2cy,", 0), 0u);
  RobotState empty;
  EXPECT_EQ(field(format_state_line(empty), "robot"), "\"\"");
}

TEST(MonitorLines, CsvRowMatchesTheHeader) {
  RobotState s;
  s.robot_id("robot-01");
  s.stamp_ns(123);
  s.cycle(9);
  const std::string header(state_csv_header());
  const std::string row = format_state_csv_row(s);
  const auto columns = [](const std::string& l) {
    std::size_t n = 1;
    for (const char c : l) {
      n += c == ',' ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(columns(header), columns(row));
  EXPECT_EQ(row.rfind("robot-01,123,9,", 0), 0u) << row;
}

// The live view's every line, the detail and the last events included, is printable: the
// screen it draws is the screen the operator sees.
TEST(MonitorLines, LiveViewIsPrintableWhateverTheSamplesHold) {
  FleetRoster roster;
  std::deque<Event> events;
  for (const std::string& h : hostile()) {
    RobotState s;
    s.robot_id(h);
    roster.on_state(s, 1);
    LoopStats l;
    l.robot_id(h);
    l.link_error(h.substr(0, 159).c_str());
    l.link_event(h.substr(0, 159).c_str());
    roster.on_stats(l, 1);
    Event e;
    e.robot_id(h);
    e.text(h);
    events.push_back(e);
  }
  for (const std::string& shown : hostile()) {
    LiveViewHeader header;
    header.robot = shown;  // also selects the detail shown
    const std::string view = format_live_view(roster, 2, events, header);
    std::istringstream in(view);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line); ++n) {
      expect_one_clean_line(line + "\n");
    }
    // Header, blank, table header + one line per robot, blank, 6 detail lines, blank, 3 loop
    // lines, the link's two texts when it has them, blank, "events", one per event: not one
    // line more, whatever the samples hold.
    const RosterEntry* r = shown_robot(roster, shown);
    ASSERT_NE(r, nullptr);
    ASSERT_TRUE(r->stats);
    const std::size_t texts = r->stats->link_error().c_str()[0] != '\0' ? 2 : 0;
    EXPECT_EQ(n, 2 + (1 + roster.robots().size()) + 1 + 6 + 1 + 3 + texts + 1 + 1 + events.size())
        << view;
  }
}

}  // namespace
}  // namespace ddmr::telemetry
