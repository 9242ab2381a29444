#pragma once

// `ddmr monitor --foxglove`: every robot of the domain as Foxglove channels (lib/foxglove)
// on a Foxglove WebSocket server (web::FoxgloveServer). A robot's nine channels are
// advertised when its first sample arrives and unadvertised when the roster says it is gone
// (its final state, or silent); a robot that comes back is advertised anew. A channel no
// client subscribed to is not encoded. The monitor's DDS reading thread calls it; the
// server's I/O thread does the sending.
//
// The path: DDS carries no desired path, so /<id>/path is the reference the robot has
// followed so far (RobotState's ref_x_m, ref_y_m, ref_theta_rad, a point per 2 cm, at most
// 2048), latched, first sent within a second and then at most every 5 s while it grows. The newest
// event is latched too: a client that subscribes late gets it first (the run's start). Message
// Data's log time and the Time messages are this machine's CLOCK_REALTIME at receipt; the messages'
// header stamps are the robot's.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ddmr/foxglove/channel_encoder.hpp"
#include "ddmr/telemetry/fleet_roster.hpp"
#include "ddmr/web/foxglove_server.hpp"

namespace ddmr::app {

class FoxgloveMonitor {
 public:
  /// Throws web::WebError when it cannot listen.
  explicit FoxgloveMonitor(const web::FoxgloveServerConfig& config);

  [[nodiscard]] std::string url() const { return server_.url(); }
  [[nodiscard]] web::WebServerStats stats() const { return server_.stats(); }

  /// After the roster took the sample: a robot the roster has gone is not advertised anew
  /// (a stopped robot's last statistics and events after its final state).
  void on_state(const telemetry::RobotState& s, const telemetry::FleetRoster& roster,
                std::uint64_t now_ns);
  void on_stats(const telemetry::LoopStats& l, const telemetry::FleetRoster& roster,
                std::uint64_t now_ns);
  void on_event(const telemetry::Event& e, const telemetry::FleetRoster& roster,
                std::uint64_t now_ns);
  /// Unadvertises the robots the roster has gone; sends the time (10 Hz) and the paths that
  /// grew. Call after each batch of samples.
  void sync(const telemetry::FleetRoster& roster, std::uint64_t now_ns);

 private:
  struct Robot {
    std::vector<std::uint32_t> channel_ids;  // by foxglove::ChannelKind
    std::vector<foxglove::PathPose> path;
    bool path_grew = false;
    std::uint64_t path_sent_ns = 0;
  };
  /// Null for a robot gone and no longer advertised.
  Robot* robot(const std::string& robot_id, const telemetry::FleetRoster& roster);
  void publish(Robot& r, foxglove::ChannelKind kind, std::uint64_t now_ns);
  void add_path_point(Robot& r, const telemetry::RobotState& s);
  void thin_path(Robot& r);

  web::FoxgloveServer server_;
  std::map<std::string, Robot, std::less<>> robots_;  // advertised
  foxglove::CdrBuffer buffer_;
  std::uint64_t last_second_ns_ = 0;
  std::uint64_t last_time_ns_ = 0;
};

}  // namespace ddmr::app
