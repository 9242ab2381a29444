// ddmr-foxglove-samples: prints, as JSON lines, one known message of every Foxglove channel
// of robot "r1" (lib/foxglove): the channel's topic, schema name, schema encoding and schema,
// its CDR bytes (base64) and the values it was made from, as the ROS 2 or IDL message holds
// them. tests/foxglove/official_decoders_test.js decodes each with Foxglove's own parsers.

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ddmr/foxglove/channel_encoder.hpp"

namespace {

using namespace ddmr;
using nlohmann::json;

std::string base64(const foxglove::CdrBuffer& b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < b.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{b[i]} << 16) |
                            (i + 1 < b.size() ? std::uint32_t{b[i + 1]} << 8 : 0u) |
                            (i + 2 < b.size() ? std::uint32_t{b[i + 2]} : 0u);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < b.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < b.size() ? k[n & 63] : '=';
  }
  return out;
}

telemetry::RobotState state() {
  telemetry::RobotState s;
  s.robot_id("r1");
  s.stamp_ns(1'700'000'000'250'000'001ull);
  s.cycle(12345);
  s.t_s(12.5);
  s.progress(0.25);
  s.x_m(1.25);
  s.y_m(-0.5);
  s.theta_rad(0.75);
  s.v_m_s(0.3);
  s.omega_rad_s(-0.2);
  s.ref_x_m(1.3);
  s.ref_y_m(-0.45);
  s.ref_theta_rad(0.7);
  s.e_m(0.004);
  s.kp(2.5);
  s.wheel_left_cmd_rad_s(6.0);
  s.wheel_right_cmd_rad_s(6.5);
  s.wheel_left_rad_s(5.9);
  s.wheel_right_rad_s(6.4);
  s.link_health(telemetry::LINK_HEALTH_DEGRADED);
  s.run_state(telemetry::RUN_STATE_TRACKING);
  return s;
}

json stamp() {
  return {{"sec", 1'700'000'000}, {"nanosec", 250'000'001}};
}
json quaternion(double yaw) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}};
}

json state_values(const telemetry::RobotState& s) {
  return {{"robot_id", s.robot_id()},
          {"stamp_ns", std::to_string(s.stamp_ns())},
          {"cycle", "12345"},
          {"t_s", s.t_s()},
          {"progress", s.progress()},
          {"x_m", s.x_m()},
          {"y_m", s.y_m()},
          {"theta_rad", s.theta_rad()},
          {"v_m_s", s.v_m_s()},
          {"omega_rad_s", s.omega_rad_s()},
          {"ref_x_m", s.ref_x_m()},
          {"e_m", s.e_m()},
          {"kp", s.kp()},
          {"wheel_left_rad_s", s.wheel_left_rad_s()},
          {"link_health", 1},
          {"run_state", 1}};
}

void print(foxglove::ChannelKind kind, const foxglove::CdrBuffer& bytes, const json& values) {
  const auto channels = foxglove::robot_channels("r1");
  const foxglove::ChannelSpec& c = channels[static_cast<std::size_t>(kind)];
  const json line{
      {"topic", c.topic},   {"schemaName", c.schema_name}, {"schemaEncoding", c.schema_encoding},
      {"schema", c.schema}, {"data", base64(bytes)},       {"expected", values}};
  std::printf("%s\n", line.dump().c_str());
}

void print_state_channels() {
  const telemetry::RobotState s = state();
  foxglove::CdrBuffer b;
  foxglove::encode_state(s, b);
  print(foxglove::ChannelKind::kState, b, state_values(s));
  const json header{{"stamp", stamp()}, {"frame_id", "odom"}};
  foxglove::encode_odometry(s, b);
  print(foxglove::ChannelKind::kOdometry, b,
        {{"header", header},
         {"child_frame_id", "r1/base_link"},
         {"pose",
          {{"pose",
            {{"position", {{"x", 1.25}, {"y", -0.5}, {"z", 0.0}}},
             {"orientation", quaternion(0.75)}}}}},
         {"twist", {{"twist", {{"linear", {{"x", 0.3}}}, {"angular", {{"z", -0.2}}}}}}}});
  foxglove::encode_reference_pose(s, b);
  print(foxglove::ChannelKind::kReferencePose, b,
        {{"header", header},
         {"pose", {{"position", {{"x", 1.3}, {"y", -0.45}}}, {"orientation", quaternion(0.7)}}}});
  foxglove::encode_transforms(s, b);
  print(foxglove::ChannelKind::kTransforms, b,
        {{"transforms",
          {{{"header", header},
            {"child_frame_id", "r1/base_link"},
            {"transform",
             {{"translation", {{"x", 1.25}, {"y", -0.5}}}, {"rotation", quaternion(0.75)}}}}}}});
  foxglove::encode_wheels(s, b);
  print(foxglove::ChannelKind::kWheels, b,
        {{"header", {{"stamp", stamp()}, {"frame_id", "r1/base_link"}}},
         {"name", {"wheel_left", "wheel_right", "wheel_left_cmd", "wheel_right_cmd"}},
         {"velocity", {5.9, 6.4, 6.0, 6.5}}});
}

void print_other_channels() {
  telemetry::LoopStats st;
  st.robot_id("r1");
  st.stamp_ns(1'700'000'000'250'000'001ull);
  st.cycles(1000);
  st.overruns(3);
  st.wake_p99_us(87.5);
  st.link_state(telemetry::LINK_STATE_ACTIVE);
  st.link_error("none \"quoted\"");
  foxglove::CdrBuffer b;
  foxglove::encode_loop_stats(st, b);
  print(foxglove::ChannelKind::kLoopStats, b,
        {{"robot_id", "r1"},
         {"cycles", "1000"},
         {"overruns", "3"},
         {"wake_p99_us", 87.5},
         {"link_state", 2},
         {"link_error", "none \"quoted\""}});
  foxglove::encode_diagnostics(st, b);
  print(foxglove::ChannelKind::kDiagnostics, b,
        {{"header", {{"stamp", stamp()}, {"frame_id", ""}}},
         {"status",
          {{{"level", 0}, {"name", "r1/link"}, {"hardware_id", "r1"}},
           {{"level", 1}, {"name", "r1/loop"}, {"hardware_id", "r1"}}}}});
  telemetry::Event ev;
  ev.robot_id("r1");
  ev.number(7);
  ev.kind(telemetry::EVENT_KIND_COMMAND);
  ev.text("pause from operator");
  ev.command_writer()[0] = 0xAB;
  ev.command_number(9);
  foxglove::encode_event(ev, b);
  print(foxglove::ChannelKind::kEvents, b,
        {{"robot_id", "r1"},
         {"number", 7},
         {"kind", 9},
         {"text", "pause from operator"},
         {"command_number", 9}});
  const std::vector<foxglove::PathPose> poses{{0.0, 0.0, 0.0}, {0.5, 0.25, 1.0}};
  foxglove::encode_path(poses, 1'700'000'000'250'000'001ull, b);
  const json header{{"stamp", stamp()}, {"frame_id", "odom"}};
  print(foxglove::ChannelKind::kPath, b,
        {{"header", header},
         {"poses",
          {{{"header", header}, {"pose", {{"position", {{"x", 0.0}, {"y", 0.0}}}}}},
           {{"header", header},
            {"pose",
             {{"position", {{"x", 0.5}, {"y", 0.25}}}, {"orientation", quaternion(1.0)}}}}}}});
}

}  // namespace

int main() {
  print_state_channels();
  print_other_channels();
  return 0;
}
