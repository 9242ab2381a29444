#include "ddmr/telemetry/topic_grants.hpp"

#include <stdexcept>

#include "ddmr/scenario/robot_id.hpp"
#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/telemetry/ros2_namespace.hpp"
#include "ddmr/telemetry/topics.hpp"

namespace ddmr::telemetry {

namespace {

/// The ROS 2 topics of one robot's namespace, or of every robot's (`*`: the permissions'
/// topic names are fnmatch patterns, by the DDS Security specification).
std::vector<std::string> ros2_topics(const std::string* robot_id) {
  std::vector<std::string> names;
  for (const TopicSpec& t : kTopics) {
    if (t.family == TopicFamily::kRos2) {
      if (robot_id != nullptr) {
        names.push_back(topic_name(t, *robot_id));
      } else {
        const std::string_view n = t.name;
        const std::size_t at = n.find("<robot_id>");
        names.push_back(std::string(n.substr(0, at)) + "*" +
                        std::string(n.substr(at + std::string_view("<robot_id>").size())));
      }
    }
  }
  return names;
}

}  // namespace

security::TopicGrants topic_grants(security::Role role, const RobotScope& scope) {
  std::vector<std::string> ddmr;
  for (const TopicSpec& t : kTopics) {
    if (t.family == TopicFamily::kDdmr) {
      ddmr.emplace_back(t.name);
    }
  }
  const std::string commands = topic(TopicId::kCommands).name;
  security::TopicGrants g;
  switch (role) {
    case security::Role::kRobot: {
      if (const std::string why = scenario::robot_id_problem(scope.robot_id); !why.empty()) {
        throw std::invalid_argument("a robot enclave needs its robot id (--robot-id): " + why);
      }
      const std::string own = robot_partition(scope.robot_id);
      g.publish.push_back({ddmr, {own}});
      g.publish.push_back({ros2_topics(&scope.robot_id), {}});  // its own namespace only
      g.subscribe.push_back(
          {{commands, topic(TopicId::kRobotState).name, topic(TopicId::kEvents).name}, {own}});
      break;
    }
    case security::Role::kMonitor:
      g.subscribe.push_back({ddmr, {kAllRobotsPartition}});
      g.subscribe.push_back({ros2_topics(nullptr), {}});
      break;
    case security::Role::kOperator: {
      std::vector<std::string> partitions;
      for (const std::string& r : scope.robots) {
        if (const std::string why = scenario::robot_id_problem(r); !why.empty()) {
          throw std::invalid_argument("--robots: '" + r + "': " + why);
        }
        partitions.push_back(robot_partition(r));
      }
      if (partitions.empty()) {
        partitions.emplace_back(kAllRobotsPartition);
      }
      g.publish.push_back({{commands}, partitions});
      g.subscribe.push_back({ddmr, partitions});
      break;
    }
  }
  return g;
}

}  // namespace ddmr::telemetry
