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
};

}  // namespace ddmr::telemetry
