#include "ddmr/telemetry/topic_grants.hpp"

#include "ddmr/telemetry/topics.hpp"

namespace ddmr::telemetry {

security::TopicGrants topic_grants(security::Role role) {
  security::TopicGrants g;
  for (const TopicSpec& t : kTopics) {
    const bool telemetry = t.family != TopicFamily::kOperator;
    switch (role) {
      case security::Role::kRobot:
        (telemetry ? g.publish : g.subscribe).emplace_back(t.name);
        if (t.id == TopicId::kRobotState || t.id == TopicId::kEvents) {
          g.subscribe.emplace_back(t.name);
        }
        break;
      case security::Role::kMonitor:
        if (telemetry) {
          g.subscribe.emplace_back(t.name);
        }
        break;
      case security::Role::kOperator:
        (telemetry ? g.subscribe : g.publish).emplace_back(t.name);
        break;
    }
  }
  return g;
}

}  // namespace ddmr::telemetry
