#pragma once

#include <string>

namespace ddmr::telemetry {

struct DdsConfig {
  int domain_id = 0;
  std::string robot_id = "ddmr";
  /// A Fast DDS XML profile file (config/dds/udp.xml, config/dds/shm.xml); empty = the
  /// library's defaults (shared memory and UDP).
  std::string profile_file;
  std::string participant_profile = "ddmr_participant";
  bool ros2_compat = false;  ///< also publish nav_msgs/Odometry and geometry_msgs/PoseStamped
  /// "IPV4:PORT" of a Fast DDS Discovery Server (`fastdds discovery -i 0 -l IPV4 -p PORT`):
  /// the participant is its client and discovers peers through it only. Empty: simple
  /// discovery (multicast), or whatever the profile and ROS_DISCOVERY_SERVER say.
  std::string discovery_server;
  /// DDS Security (docs/security.md): a keystore (ddmr keys) and this participant's enclave
  /// in it. Empty keystore: plain DDS. Set, the participant is secured or not created at all.
  std::string keystore;
  std::string enclave;
  [[nodiscard]] bool secured() const noexcept { return !keystore.empty(); }
};

}  // namespace ddmr::telemetry
