#pragma once

// What each DDS Security role may publish and subscribe to, from the topics table
// (topics.hpp), for the permissions `ddmr keys enclave` signs (docs/security.md).

#include <string>
#include <vector>

#include "ddmr/security/keystore.hpp"
#include "ddmr/security/keystore_builder.hpp"

namespace ddmr::telemetry {

/// The robots an enclave's grants are for (robot_partition.hpp): a robot's own id (required
/// for the robot role), the robots an operator may command (empty: every robot). A monitor
/// reads every robot.
struct RobotScope {
  std::string robot_id;
  std::vector<std::string> robots;
};

/// robot: publishes every ddmr topic in its own partition and the ROS 2 topics in the
/// default one, reads the commands (and the robot states and events, to find a duplicate
/// robot id) in its own partition. monitor: reads the ddmr topics of every robot and the
/// ROS 2 topics, writes nothing. operator: reads the ddmr topics and writes the commands in
/// the partitions of its robots. Throws std::invalid_argument for a robot without an id or
/// an id that breaks the robot-id rule.
[[nodiscard]] security::TopicGrants topic_grants(security::Role role, const RobotScope& scope = {});

}  // namespace ddmr::telemetry
