#include "ddmr/telemetry/topic_qos.hpp"

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <algorithm>

namespace ddmr::telemetry {

eprosima::fastdds::dds::PublisherQos publisher_qos(const std::string& partition) {
  eprosima::fastdds::dds::PublisherQos q = eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT;
  if (!partition.empty()) {
    q.partition().push_back(partition.c_str());
  }
  return q;
}

eprosima::fastdds::dds::SubscriberQos subscriber_qos(const std::string& partition) {
  eprosima::fastdds::dds::SubscriberQos q = eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT;
  if (!partition.empty()) {
    q.partition().push_back(partition.c_str());
  }
  return q;
}

using namespace eprosima::fastdds::dds;

namespace {

ReliabilityQosPolicyKind reliability_kind(Reliability r) {
  return r == Reliability::kReliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
}

DurabilityQosPolicyKind durability_kind(Durability d) {
  return d == Durability::kTransientLocal ? TRANSIENT_LOCAL_DURABILITY_QOS
                                          : VOLATILE_DURABILITY_QOS;
}

eprosima::fastrtps::Duration_t duration_of_ns(std::int64_t ns) {
  return {static_cast<std::int32_t>(ns / 1'000'000'000),
          static_cast<std::uint32_t>(ns % 1'000'000'000)};
}

// The policies writers and readers share; deadline 0 keeps the default (infinite).
template <typename Qos>
void set_common(Qos& q, const TopicQos& t, int depth) {
  q.reliability().kind = reliability_kind(t.reliability);
  q.durability().kind = durability_kind(t.durability);
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  if (t.deadline_ms > 0) {
    q.deadline().period = duration_of_ns(t.deadline_ms * 1'000'000);
  }
}

}  // namespace

DataWriterQos writer_qos(const TopicQos& t) {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  set_common(q, t, t.writer_depth);
  q.reliability().max_blocking_time = duration_of_ns(kWriterMaxBlockingNs);
  return q;
}

DataReaderQos reader_qos(const TopicQos& t) {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  set_common(q, t, t.reader_depth);
  // One instance per robot: Fast DDS's default caps a reader at 10 instances and rejects the
  // samples of an 11th robot until one of the ten leaves (the fleet test found it). The cap
  // is kReaderMaxRobots instead, far above a fleet a monitor can show, and finite: on an
  // unsecured domain any participant can invent robot ids, and each costs memory.
  // KEEP_LAST holds at most the depth per robot; Fast DDS checks max_samples against
  // max_instances x max_samples_per_instance.
  const int per_robot = std::max(1, t.reader_depth);
  q.resource_limits().max_instances = kReaderMaxRobots;
  q.resource_limits().max_samples_per_instance = per_robot;
  q.resource_limits().max_samples = kReaderMaxRobots * per_robot;
  return q;
}

}  // namespace ddmr::telemetry
