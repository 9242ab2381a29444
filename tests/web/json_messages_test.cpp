#include "ddmr/web/json_messages.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace ddmr::web {
namespace {

using nlohmann::json;

telemetry::RobotState sample() {
  telemetry::RobotState s;
  s.robot_id("alpha");
  s.stamp_ns(1'700'000'000'123'456'789ull);
  s.cycle(4321);
  s.t_s(12.34);
  s.progress(0.25);
  s.x_m(0.123456789);
  s.y_m(-1.5);
  s.theta_rad(0.5);
  s.ref_x_m(0.125);
  s.ref_y_m(-1.4995);
  s.e_x_m(0.001);
  s.e_y_m(-0.002);
  s.e_theta_rad(0.01);
  s.e_m(0.0022360679);
  s.kp(11.0);
  s.ki(0.5);
  s.kd(0.25);
  s.wheel_left_cmd_rad_s(3.0);
  s.wheel_right_cmd_rad_s(3.5);
  s.wheel_left_rad_s(2.9);
  s.wheel_right_rad_s(3.4);
  s.link_health(telemetry::LINK_HEALTH_DEGRADED);
  s.run_state(telemetry::RUN_STATE_HOLDING);
  s.cov_xx_m2(1.23456789e-6);
  s.cov_xy_m2(-2.5e-7);
  s.cov_yy_m2(3.25e-6);
  s.cov_x_theta_m_rad(-4.123456789e-8);
  s.cov_y_theta_m_rad(5.5e-8);
  s.cov_theta_theta_rad2(6.0e-5);
  return s;
}

TEST(JsonMessages, RoundsToSevenSignificantDigits) {
  EXPECT_DOUBLE_EQ(round_significant(0.123456789), 0.1234568);
  EXPECT_DOUBLE_EQ(round_significant(-98765432.1), -98765430.0);
  EXPECT_DOUBLE_EQ(round_significant(1.5e-9), 1.5e-9);
  EXPECT_EQ(round_significant(0.0), 0.0);
}

// JSON has no NaN or infinity: an unknown value must reach the page as null (which the page
// shows as "-"), and the message must still parse.
TEST(JsonMessages, AnUnknownValueIsNullNotInvalidJson) {
  telemetry::RobotState s = sample();
  s.e_m(std::numeric_limits<double>::quiet_NaN());
  s.x_m(std::numeric_limits<double>::infinity());
  const std::string text = state_message(s);
  const json j = json::parse(text);  // throws on invalid JSON
  EXPECT_TRUE(j["e_m"].is_null()) << text;
  EXPECT_TRUE(j["x_m"].is_null()) << text;
  EXPECT_DOUBLE_EQ(j["y_m"].get<double>(), -1.5);
}

TEST(JsonMessages, AStateCarriesEveryFieldTheViewDraws) {
  const json j = json::parse(state_message(sample()));
  EXPECT_EQ(j["type"], "state");
  EXPECT_EQ(j["robot"], "alpha");
  EXPECT_EQ(j["stamp_ns"].get<std::uint64_t>(), 1'700'000'000'123'456'789ull);  // exact
  EXPECT_EQ(j["cycle"], 4321);
  EXPECT_DOUBLE_EQ(j["t_s"].get<double>(), 12.34);
  EXPECT_DOUBLE_EQ(j["x_m"].get<double>(), 0.1234568);
  EXPECT_DOUBLE_EQ(j["ref_y_m"].get<double>(), -1.4995);
  EXPECT_DOUBLE_EQ(j["e_m"].get<double>(), 0.002236068);
  EXPECT_DOUBLE_EQ(j["kp"].get<double>(), 11.0);
  EXPECT_DOUBLE_EQ(j["wheel_right_rad_s"].get<double>(), 3.4);
  EXPECT_EQ(j["link_health"], "degraded");
  EXPECT_EQ(j["run_state"], "holding");
  for (const char* key :
       {"progress", "y_m", "theta_rad", "v_m_s", "omega_rad_s", "ref_x_m", "ref_theta_rad",
        "ref_v_m_s", "ref_omega_rad_s", "e_x_m", "e_y_m", "e_theta_rad", "ki", "kd",
        "wheel_left_cmd_rad_s", "wheel_right_cmd_rad_s", "wheel_left_rad_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LT(state_message(sample()).size(), 800u);
  EXPECT_EQ(json::parse(latest_state_message(sample()))["type"], "latest");
}

// The estimate's covariance, for the page's 3-sigma ellipse: the IDL's six entries by their
// names, seven significant digits as every number.
TEST(JsonMessages, AStateCarriesTheCovariance) {
  const json j = json::parse(state_message(sample()));
  EXPECT_DOUBLE_EQ(j["cov_xx_m2"].get<double>(), 1.234568e-6);
  EXPECT_DOUBLE_EQ(j["cov_xy_m2"].get<double>(), -2.5e-7);
  EXPECT_DOUBLE_EQ(j["cov_yy_m2"].get<double>(), 3.25e-6);
  EXPECT_DOUBLE_EQ(j["cov_x_theta_m_rad"].get<double>(), -4.123457e-8);
  EXPECT_DOUBLE_EQ(j["cov_y_theta_m_rad"].get<double>(), 5.5e-8);
  EXPECT_DOUBLE_EQ(j["cov_theta_theta_rad2"].get<double>(), 6.0e-5);
}

TEST(JsonMessages, StatsAndEventsUseTheMonitorsWords) {
  telemetry::LoopStats l;
  l.robot_id("alpha");
  l.cycles(100);
  l.wake_p99_us(87.5);
  l.exec_max_us(12.0);
  l.dds_drops(3);
  l.link_state(telemetry::LINK_STATE_ACTIVE);
  l.link_error("open failed: \"/dev/ttyACM0\"");
  const json js = json::parse(stats_message(l));
  EXPECT_EQ(js["type"], "stats");
  EXPECT_EQ(js["cycles"], 100);
  EXPECT_DOUBLE_EQ(js["wake_p99_us"].get<double>(), 87.5);
  EXPECT_EQ(js["dds_drops"], 3);
  EXPECT_EQ(js["link_state"], "active");
  EXPECT_EQ(js["link_error"], "open failed: \"/dev/ttyACM0\"");

  telemetry::Event e;
  e.robot_id("alpha");
  e.number(7);
  e.kind(telemetry::EVENT_KIND_LINK_LOST);
  e.text("link lost \xff at t = 3 s");  // not UTF-8: replaced, never an exception
  const json je = json::parse(event_message(e));
  EXPECT_EQ(je["type"], "event");
  EXPECT_EQ(je["number"], 7);
  EXPECT_EQ(je["kind"], "link lost");
  EXPECT_EQ(je["text"], "link lost \xEF\xBF\xBD at t = 3 s");
}

TEST(JsonMessages, TheRosterListsEveryRobotGoneOrNot) {
  constexpr std::int64_t kS = 1'000'000'000;
  telemetry::FleetRoster roster(3 * kS);
  telemetry::RobotState a = sample();
  a.run_state(telemetry::RUN_STATE_TRACKING);
  roster.on_state(a, 1 * kS);
  telemetry::RobotState b = sample();
  b.robot_id("bravo");
  b.run_state(telemetry::RUN_STATE_STOPPED);
  roster.on_state(b, 1 * kS);
  telemetry::Event e;
  e.robot_id("charlie");
  e.text("started");
  roster.on_event(e, 1 * kS);
  const json j = json::parse(roster_message(roster, 2 * kS, 17, {2, 100, 5, 1}));
  EXPECT_EQ(j["type"], "roster");
  EXPECT_EQ(j["domain"], 17);
  EXPECT_EQ(j["web"]["clients"], 2);
  EXPECT_EQ(j["web"]["sent"], 100);
  EXPECT_EQ(j["web"]["dropped"], 5);
  ASSERT_EQ(j["robots"].size(), 3u);
  const json& ra = j["robots"][0];
  EXPECT_EQ(ra["robot"], "alpha");
  EXPECT_EQ(ra["run_state"], "tracking");
  EXPECT_EQ(ra["gone"], false);
  EXPECT_DOUBLE_EQ(ra["age_s"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(ra["e_m"].get<double>(), 0.002236068);
  EXPECT_TRUE(ra["wake_p99_us"].is_null());  // no statistics yet
  EXPECT_EQ(j["robots"][1]["gone"], true);
  EXPECT_EQ(j["robots"][1]["gone_reason"], "stopped");
  EXPECT_TRUE(j["robots"][2]["run_state"].is_null());
  EXPECT_EQ(j["robots"][2]["last_event"], "started");
}

TEST(JsonMessages, TheHistoryIsColumnByColumn) {
  TraceHistory h(16);
  for (int k = 0; k < 3; ++k) {
    telemetry::RobotState s = sample();
    s.t_s(0.5 * k);
    s.x_m(0.1 * k);
    h.add(s);
  }
  const json j = json::parse(history_message("alpha", h));
  EXPECT_EQ(j["type"], "history");
  EXPECT_EQ(j["robot"], "alpha");
  EXPECT_EQ(j["stride"], 1);
  EXPECT_EQ(j["points"]["t_s"], json({0.0, 0.5, 1.0}));
  EXPECT_EQ(j["points"]["x_m"], json({0.0, 0.1, 0.2}));
  EXPECT_EQ(j["points"].size(), 16u);
  for (const auto& [name, column] : j["points"].items()) {
    EXPECT_EQ(column.size(), 3u) << name;
  }
}

}  // namespace
}  // namespace ddmr::web
