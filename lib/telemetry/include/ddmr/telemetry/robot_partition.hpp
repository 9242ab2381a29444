#pragma once

// The DDS partition of a robot: every ddmr topic (states, loop statistics, events, commands)
// is written and read in the partition "ddmr_robot_<id>" of the robot it is about, so that
// DDS Security's permissions can grant per robot (`ddmr keys enclave --robot-id`, `--robots`:
// a grant names the partitions an identity may publish and subscribe in, and Fast DDS's
// access control refuses any other, locally and at the remote end). A monitor reads
// "ddmr_robot_*". The ROS 2 topics stay in the default partition (ROS 2 uses none). A
// receiver believes a sample's robot_id only when its writer publishes in that robot's
// partition by name (PeerIdentities::writer_may_publish), never through a wildcard.
// Partitions rather than per-robot topic names: one reader sees every robot (ROS 2 puts
// robots in namespaces instead, and its tools discover the names; a DDS reader cannot
// subscribe to a pattern of topic names). docs/security.md, "Per-robot permissions".

#include <string>
#include <string_view>
#include <vector>

namespace ddmr::telemetry {

inline constexpr std::string_view kRobotPartitionPrefix = "ddmr_robot_";
/// Every robot's partition, for readers of the whole fleet.
inline constexpr const char* kAllRobotsPartition = "ddmr_robot_*";

/// "ddmr_robot_<id>".
[[nodiscard]] std::string robot_partition(std::string_view robot_id);

/// Whether a writer in `partitions` may publish samples of `robot_id`: one of them is that
/// robot's partition, exactly (a wildcard grants nothing).
[[nodiscard]] bool partitions_grant(const std::vector<std::string>& partitions,
                                    std::string_view robot_id);

}  // namespace ddmr::telemetry
