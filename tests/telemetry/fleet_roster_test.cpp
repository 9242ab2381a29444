#include "ddmr/telemetry/fleet_roster.hpp"

#include <gtest/gtest.h>

namespace ddmr::telemetry {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

RobotState state(const std::string& id, RunState run, double e_m = 0.0) {
  RobotState s;
  s.robot_id(id);
  s.run_state(run);
  s.e_m(e_m);
  return s;
}

LoopStats stats(const std::string& id) {
  LoopStats l;
  l.robot_id(id);
  l.wake_p99_us(42.0);
  return l;
}

TEST(FleetRoster, ListsEveryRobotInIdOrderWithItsLatestSample) {
  FleetRoster roster;
  roster.on_state(state("charlie", RUN_STATE_TRACKING, 0.003), 1 * kS);
  roster.on_state(state("alpha", RUN_STATE_TRACKING, 0.001), 1 * kS);
  roster.on_state(state("bravo", RUN_STATE_WAITING), 1 * kS);
  roster.on_state(state("alpha", RUN_STATE_TRACKING, 0.002), 2 * kS);
  roster.on_stats(stats("bravo"), 2 * kS);
  ASSERT_EQ(roster.robots().size(), 3u);
  EXPECT_EQ(roster.robots()[0].robot_id, "alpha");
  EXPECT_EQ(roster.robots()[1].robot_id, "bravo");
  EXPECT_EQ(roster.robots()[2].robot_id, "charlie");
  const RosterEntry* a = roster.find("alpha");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->state_samples, 2u);
  EXPECT_DOUBLE_EQ(a->state->e_m(), 0.002);
  EXPECT_EQ(a->last_seen_ns, 2 * kS);
  EXPECT_FALSE(a->stats.has_value());
  EXPECT_DOUBLE_EQ(roster.find("bravo")->stats->wake_p99_us(), 42.0);
  EXPECT_EQ(roster.find("delta"), nullptr);
}

TEST(FleetRoster, ARobotSilentPastTheTimeoutIsGoneTheOthersStay) {
  FleetRoster roster(3 * kS);
  roster.on_state(state("a", RUN_STATE_TRACKING), 0);
  roster.on_state(state("b", RUN_STATE_TRACKING), 0);
  roster.on_state(state("b", RUN_STATE_TRACKING), 2 * kS);
  EXPECT_TRUE(roster.expire(3 * kS).empty());  // exactly the timeout: not yet
  const auto went = roster.expire(3 * kS + 1);
  ASSERT_EQ(went.size(), 1u);
  EXPECT_EQ(went[0], "a");
  EXPECT_TRUE(roster.find("a")->gone);
  EXPECT_EQ(roster.find("a")->gone_reason, "silent");
  EXPECT_FALSE(roster.find("b")->gone);
  EXPECT_TRUE(roster.expire(4 * kS).empty());  // reported once
  EXPECT_EQ(roster.expire(5 * kS + 1), std::vector<std::string>{"b"});
}

TEST(FleetRoster, TheFinalStateMakesARobotGoneAtOnce) {
  for (const auto& [run, why] :
       {std::pair{RUN_STATE_DONE, "done"}, std::pair{RUN_STATE_FAULT, "fault"},
        std::pair{RUN_STATE_STOPPED, "stopped"}}) {
    FleetRoster roster;
    roster.on_state(state("a", RUN_STATE_TRACKING), 0);
    roster.on_state(state("a", run), 1);
    EXPECT_TRUE(roster.find("a")->gone) << why;
    EXPECT_EQ(roster.find("a")->gone_reason, why);
    EXPECT_TRUE(roster.expire(100 * kS).empty()) << "already gone";
  }
  for (RunState live : {RUN_STATE_WAITING, RUN_STATE_TRACKING, RUN_STATE_HOLDING, RUN_STATE_PAUSED,
                        RUN_STATE_ESTOPPED}) {
    FleetRoster roster;
    roster.on_state(state("a", live), 0);
    EXPECT_FALSE(roster.find("a")->gone) << live;
  }
}

TEST(FleetRoster, AGoneRobotComesBackForANewRunNotForItsLastStatistics) {
  FleetRoster roster;
  roster.on_state(state("a", RUN_STATE_DONE), 0);
  roster.on_stats(stats("a"), 1);  // the run's last statistics, after its final state
  Event e;
  e.robot_id("a");
  roster.on_event(e, 2);
  EXPECT_TRUE(roster.find("a")->gone);
  roster.on_state(state("a", RUN_STATE_WAITING), 3);  // a new run with this id
  EXPECT_FALSE(roster.find("a")->gone);
  EXPECT_TRUE(roster.find("a")->gone_reason.empty());
}

TEST(FleetRoster, ASilentRobotComesBackForAnySample) {
  FleetRoster roster(kS);
  roster.on_state(state("a", RUN_STATE_TRACKING), 0);
  (void)roster.expire(2 * kS);
  ASSERT_TRUE(roster.find("a")->gone);
  roster.on_stats(stats("a"), 3 * kS);
  EXPECT_FALSE(roster.find("a")->gone);
}

}  // namespace
}  // namespace ddmr::telemetry
