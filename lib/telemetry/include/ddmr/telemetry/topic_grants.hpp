#pragma once

// What each DDS Security role may publish and subscribe to, from the topics table
// (topics.hpp), for the permissions `ddmr keys enclave` signs (docs/security.md).

#include "ddmr/security/keystore.hpp"
#include "ddmr/security/keystore_builder.hpp"

namespace ddmr::telemetry {

/// robot: publishes every ddmr and ROS 2 topic, reads the commands (and the robot states
/// and events, to find a duplicate robot id). monitor: reads the ddmr and ROS 2 topics, writes
/// nothing. operator: reads them too and writes the commands.
[[nodiscard]] security::TopicGrants topic_grants(security::Role role);

}  // namespace ddmr::telemetry
