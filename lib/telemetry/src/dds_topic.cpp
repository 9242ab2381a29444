#include "ddmr/telemetry/dds_topic.hpp"

#include <fastdds/dds/topic/Topic.hpp>
#include <string>

#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetryPubSubTypes.h"
#include "ddmr/telemetry/gen/ros2_msgsPubSubTypes.h"
#include "ddmr/telemetry/guarded_type.hpp"
#include "ddmr/telemetry/topic_qos.hpp"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;

TypeSupport type_support(TopicId id) {
  switch (id) {
    case TopicId::kRobotState:
      return TypeSupport(new GuardedType<RobotStatePubSubType>());
    case TopicId::kLoopStats:
      return TypeSupport(new GuardedType<LoopStatsPubSubType>());
    case TopicId::kEvents:
      return TypeSupport(new GuardedType<EventPubSubType>());
    case TopicId::kRos2Odometry:
      return TypeSupport(new GuardedType<nav_msgs::msg::dds_::Odometry_PubSubType>());
    case TopicId::kRos2ReferencePose:
      return TypeSupport(new GuardedType<geometry_msgs::msg::dds_::PoseStamped_PubSubType>());
    case TopicId::kCommands:
      return TypeSupport(new GuardedType<CommandPubSubType>());
  }
  throw DdsError("no IDL type for topic id " + std::to_string(static_cast<int>(id)));
}

namespace {

// The row's topic on participant p, its type registered first. Creating a topic twice on
// one participant fails: each process creates each topic once.
Topic* create_topic(DomainParticipant& p, const TopicSpec& spec, const std::string& name) {
  TypeSupport support = type_support(spec.id);
  if (support.get_type_name() != spec.type_name) {
    throw DdsError(std::string("topic ") + spec.name + ": the table names type " + spec.type_name +
                   " but its IDL type is " + support.get_type_name());
  }
  if (support.register_type(&p) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("cannot register DDS type ") + spec.type_name);
  }
  Topic* topic = p.create_topic(name, spec.type_name, TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw DdsError("cannot create DDS topic " + name);
  }
  return topic;
}

}  // namespace

DataWriter* create_writer(DomainParticipant& participant, Publisher& publisher, TopicId id,
                          const std::string& name) {
  const TopicSpec& spec = topic(id);
  const std::string topic_name = name.empty() ? std::string(spec.name) : name;
  DataWriter* w = publisher.create_datawriter(create_topic(participant, spec, topic_name),
                                              writer_qos(spec.qos));
  if (w == nullptr) {
    throw DdsError("cannot create a DDS writer for " + topic_name);
  }
  return w;
}

DataReader* create_reader(DomainParticipant& participant, Subscriber& subscriber, TopicId id) {
  const TopicSpec& spec = topic(id);
  DataReader* r = subscriber.create_datareader(create_topic(participant, spec, spec.name),
                                               reader_qos(spec.qos));
  if (r == nullptr) {
    throw DdsError(std::string("cannot create a DDS reader for ") + spec.name);
  }
  return r;
}

}  // namespace ddmr::telemetry
