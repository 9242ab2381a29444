#include "ddmr/web/json_messages.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ddmr/telemetry/wire_enums.hpp"

namespace ddmr::web {

using nlohmann::json;

double round_significant(double value, int digits) noexcept {
  if (!std::isfinite(value) || value == 0.0) {
    return value;
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return std::strtod(text, nullptr);
}

namespace {

double r(double v) {
  return round_significant(v);
}

}  // namespace

json to_json(const telemetry::RobotState& s) {
  return json{{"robot", s.robot_id()},
              {"stamp_ns", s.stamp_ns()},
              {"cycle", s.cycle()},
              {"t_s", r(s.t_s())},
              {"progress", r(s.progress())},
              {"x_m", r(s.x_m())},
              {"y_m", r(s.y_m())},
              {"theta_rad", r(s.theta_rad())},
              {"v_m_s", r(s.v_m_s())},
              {"omega_rad_s", r(s.omega_rad_s())},
              {"ref_x_m", r(s.ref_x_m())},
              {"ref_y_m", r(s.ref_y_m())},
              {"ref_theta_rad", r(s.ref_theta_rad())},
              {"ref_v_m_s", r(s.ref_v_m_s())},
              {"ref_omega_rad_s", r(s.ref_omega_rad_s())},
              {"e_x_m", r(s.e_x_m())},
              {"e_y_m", r(s.e_y_m())},
              {"e_theta_rad", r(s.e_theta_rad())},
              {"e_m", r(s.e_m())},
              {"kp", r(s.kp())},
              {"ki", r(s.ki())},
              {"kd", r(s.kd())},
              {"wheel_left_cmd_rad_s", r(s.wheel_left_cmd_rad_s())},
              {"wheel_right_cmd_rad_s", r(s.wheel_right_cmd_rad_s())},
              {"wheel_left_rad_s", r(s.wheel_left_rad_s())},
              {"wheel_right_rad_s", r(s.wheel_right_rad_s())},
              {"link_health", telemetry::to_string(s.link_health())},
              {"run_state", telemetry::to_string(s.run_state())},
              {"cov_xx_m2", r(s.cov_xx_m2())},
              {"cov_xy_m2", r(s.cov_xy_m2())},
              {"cov_yy_m2", r(s.cov_yy_m2())},
              {"cov_x_theta_m_rad", r(s.cov_x_theta_m_rad())},
              {"cov_y_theta_m_rad", r(s.cov_y_theta_m_rad())},
              {"cov_theta_theta_rad2", r(s.cov_theta_theta_rad2())}};
}

json to_json(const telemetry::LoopStats& l) {
  return json{{"robot", l.robot_id()},
              {"stamp_ns", l.stamp_ns()},
              {"cycles", l.cycles()},
              {"overruns", l.overruns()},
              {"wake_p50_us", r(l.wake_p50_us())},
              {"wake_p99_us", r(l.wake_p99_us())},
              {"wake_p999_us", r(l.wake_p999_us())},
              {"wake_max_us", r(l.wake_max_us())},
              {"exec_p50_us", r(l.exec_p50_us())},
              {"exec_p99_us", r(l.exec_p99_us())},
              {"exec_max_us", r(l.exec_max_us())},
              {"sensor_drops", l.sensor_drops()},
              {"command_drops", l.command_drops()},
              {"telemetry_drops", l.telemetry_drops()},
              {"dds_drops", l.dds_drops()},
              {"link_faults", l.link_faults()},
              {"link_state", telemetry::to_string(l.link_state())},
              {"crc_errors", l.crc_errors()},
              {"sequence_gaps", l.sequence_gaps()},
              {"reconnects", l.reconnects()},
              {"board_restarts", l.board_restarts()},
              {"link_error", std::string(l.link_error().c_str())},
              {"link_event", std::string(l.link_event().c_str())}};
}

json to_json(const telemetry::Event& e) {
  return json{{"robot", e.robot_id()},
              {"stamp_ns", e.stamp_ns()},
              {"number", e.number()},
              {"kind", telemetry::to_string(e.kind())},
              {"text", e.text()}};
}

namespace {

std::string typed(const char* type, json body) {
  body["type"] = type;
  // Replacement for invalid UTF-8 in a robot's text: never an exception from a sample.
  return body.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

std::string state_message(const telemetry::RobotState& s) {
  return typed("state", to_json(s));
}
std::string latest_state_message(const telemetry::RobotState& s) {
  return typed("latest", to_json(s));
}
std::string stats_message(const telemetry::LoopStats& l) {
  return typed("stats", to_json(l));
}
std::string event_message(const telemetry::Event& e) {
  return typed("event", to_json(e));
}

std::string roster_message(const telemetry::FleetRoster& roster, std::int64_t now_ns, int domain_id,
                           const WebServerStats& web) {
  json robots = json::array();
  for (const telemetry::RosterEntry& e : roster.robots()) {
    json j{{"robot", e.robot_id},
           {"samples", e.state_samples},
           {"age_s", r(static_cast<double>(now_ns - e.last_seen_ns) * 1e-9)},
           {"gone", e.gone},
           {"gone_reason", e.gone_reason}};
    j["run_state"] = e.state ? json(telemetry::to_string(e.state->run_state())) : json(nullptr);
    j["link_health"] = e.state ? json(telemetry::to_string(e.state->link_health())) : json(nullptr);
    j["e_m"] = e.state ? json(r(e.state->e_m())) : json(nullptr);
    j["t_s"] = e.state ? json(r(e.state->t_s())) : json(nullptr);
    j["progress"] = e.state ? json(r(e.state->progress())) : json(nullptr);
    j["wake_p99_us"] = e.stats ? json(r(e.stats->wake_p99_us())) : json(nullptr);
    j["last_event"] = e.last_event ? json(e.last_event->text()) : json(nullptr);
    robots.push_back(std::move(j));
  }
  return typed("roster",
               json{{"domain", domain_id},
                    {"gone_after_s", r(static_cast<double>(roster.gone_after_ns()) * 1e-9)},
                    {"robots", std::move(robots)},
                    {"web",
                     {{"clients", web.clients},
                      {"sent", web.sent},
                      {"dropped", web.dropped},
                      {"closed", web.closed}}}});
}

std::string history_message(const std::string& robot_id, const TraceHistory& h) {
  static constexpr const char* kNames[] = {"t_s",
                                           "x_m",
                                           "y_m",
                                           "ref_x_m",
                                           "ref_y_m",
                                           "e_x_m",
                                           "e_y_m",
                                           "e_theta_rad",
                                           "e_m",
                                           "kp",
                                           "ki",
                                           "kd",
                                           "wheel_left_cmd_rad_s",
                                           "wheel_right_cmd_rad_s",
                                           "wheel_left_rad_s",
                                           "wheel_right_rad_s"};
  static constexpr double TracePoint::*kFields[] = {&TracePoint::t_s,
                                                    &TracePoint::x_m,
                                                    &TracePoint::y_m,
                                                    &TracePoint::ref_x_m,
                                                    &TracePoint::ref_y_m,
                                                    &TracePoint::e_x_m,
                                                    &TracePoint::e_y_m,
                                                    &TracePoint::e_theta_rad,
                                                    &TracePoint::e_m,
                                                    &TracePoint::kp,
                                                    &TracePoint::ki,
                                                    &TracePoint::kd,
                                                    &TracePoint::wheel_left_cmd_rad_s,
                                                    &TracePoint::wheel_right_cmd_rad_s,
                                                    &TracePoint::wheel_left_rad_s,
                                                    &TracePoint::wheel_right_rad_s};
  static_assert(std::size(kNames) == std::size(kFields));
  json points = json::object();
  for (std::size_t c = 0; c < std::size(kNames); ++c) {
    json column = json::array();
    for (const TracePoint& p : h.points()) {
      column.push_back(r(p.*kFields[c]));
    }
    points[kNames[c]] = std::move(column);
  }
  return typed("history",
               json{{"robot", robot_id}, {"stride", h.stride()}, {"points", std::move(points)}});
}

}  // namespace ddmr::web
