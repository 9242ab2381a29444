#include "foxglove_monitor.hpp"

#include <cmath>

namespace ddmr::app {
namespace {

using foxglove::ChannelKind;

constexpr double kPathStepM = 0.02;
constexpr std::size_t kMaxPathPoints = 2048;
constexpr std::uint64_t kSecondNs = 1'000'000'000;
// With the time capability Foxglove's current time is the newest Time message: 10 Hz keeps
// its clock within 0.1 s of the messages' log times.
constexpr std::uint64_t kTimePeriodNs = 100'000'000;
// A path of 500 poses is 40 KB: sent again only this often while it grows.
constexpr std::uint64_t kPathPeriodNs = 5'000'000'000;

std::size_t kind_index(ChannelKind kind) {
  return static_cast<std::size_t>(kind);
}

}  // namespace

FoxgloveMonitor::FoxgloveMonitor(const web::FoxgloveServerConfig& config) : server_(config) {}

FoxgloveMonitor::Robot* FoxgloveMonitor::robot(const std::string& robot_id,
                                               const telemetry::FleetRoster& roster) {
  if (const auto it = robots_.find(robot_id); it != robots_.end())
    return &it->second;
  if (const telemetry::RosterEntry* e = roster.find(robot_id); e == nullptr || e->gone)
    return nullptr;
  std::vector<web::FoxgloveChannel> channels;
  for (const foxglove::ChannelSpec& c : foxglove::robot_channels(robot_id)) {
    channels.push_back(web::FoxgloveChannel{0, c.topic, std::string(c.message_encoding),
                                            std::string(c.schema_name),
                                            std::string(c.schema_encoding), std::string(c.schema)});
  }
  Robot r;
  r.channel_ids = server_.advertise(std::move(channels));
  return &robots_.emplace(robot_id, std::move(r)).first->second;
}

void FoxgloveMonitor::publish(Robot& r, ChannelKind kind, std::uint64_t now_ns) {
  server_.publish(r.channel_ids[kind_index(kind)], now_ns, buffer_);
}

void FoxgloveMonitor::on_state(const telemetry::RobotState& s, const telemetry::FleetRoster& roster,
                               std::uint64_t now_ns) {
  Robot* found = robot(s.robot_id(), roster);
  if (found == nullptr)
    return;
  Robot& r = *found;
  add_path_point(r, s);
  for (const ChannelKind kind :
       {ChannelKind::kState, ChannelKind::kOdometry, ChannelKind::kReferencePose,
        ChannelKind::kTransforms, ChannelKind::kWheels}) {
    if (!server_.subscribed(r.channel_ids[kind_index(kind)]))
      continue;  // encoding costs; nobody reads it
    foxglove::encode_from_state(kind, s, buffer_);
    publish(r, kind, now_ns);
  }
}

void FoxgloveMonitor::on_stats(const telemetry::LoopStats& l, const telemetry::FleetRoster& roster,
                               std::uint64_t now_ns) {
  Robot* found = robot(l.robot_id(), roster);
  if (found == nullptr)
    return;
  Robot& r = *found;
  for (const ChannelKind kind : {ChannelKind::kLoopStats, ChannelKind::kDiagnostics}) {
    if (!server_.subscribed(r.channel_ids[kind_index(kind)]))
      continue;
    foxglove::encode_from_stats(kind, l, buffer_);
    publish(r, kind, now_ns);
  }
}

void FoxgloveMonitor::on_event(const telemetry::Event& e, const telemetry::FleetRoster& roster,
                               std::uint64_t now_ns) {
  Robot* r = robot(e.robot_id(), roster);
  if (r == nullptr)
    return;
  foxglove::encode_event(e, buffer_);
  server_.publish_latched(r->channel_ids[kind_index(ChannelKind::kEvents)], now_ns, buffer_);
}

void FoxgloveMonitor::add_path_point(Robot& r, const telemetry::RobotState& s) {
  if (!std::isfinite(s.ref_x_m()) || !std::isfinite(s.ref_y_m()))
    return;
  if (!r.path.empty() &&
      std::hypot(s.ref_x_m() - r.path.back().x_m, s.ref_y_m() - r.path.back().y_m) < kPathStepM)
    return;
  r.path.push_back({s.ref_x_m(), s.ref_y_m(), s.ref_theta_rad()});
  r.path_grew = true;
  if (r.path.size() > kMaxPathPoints)
    thin_path(r);
}

// Every other point, the newest kept: the whole path at half the density.
void FoxgloveMonitor::thin_path(Robot& r) {
  std::vector<foxglove::PathPose> thinned;
  thinned.reserve(r.path.size() / 2 + 1);
  for (std::size_t i = r.path.size() % 2 == 0 ? 1 : 0; i < r.path.size(); i += 2)
    thinned.push_back(r.path[i]);
  r.path = std::move(thinned);
}

void FoxgloveMonitor::sync(const telemetry::FleetRoster& roster, std::uint64_t now_ns) {
  for (const telemetry::RosterEntry& e : roster.robots()) {
    const auto it = robots_.find(e.robot_id);
    if (e.gone && it != robots_.end()) {
      server_.unadvertise(it->second.channel_ids);
      robots_.erase(it);
    }
  }
  if (now_ns - last_time_ns_ >= kTimePeriodNs) {
    last_time_ns_ = now_ns;
    server_.broadcast_time(now_ns);
  }
  if (now_ns - last_second_ns_ < kSecondNs)
    return;
  last_second_ns_ = now_ns;
  for (auto& [id, r] : robots_) {
    if (!r.path_grew || (r.path_sent_ns != 0 && now_ns - r.path_sent_ns < kPathPeriodNs))
      continue;
    r.path_grew = false;
    r.path_sent_ns = now_ns;
    foxglove::encode_path(r.path, now_ns, buffer_);
    server_.publish_latched(r.channel_ids[kind_index(ChannelKind::kPath)], now_ns, buffer_);
  }
}

}  // namespace ddmr::app
