#pragma once

// A topics-table row (topics.hpp) as Fast DDS entities: its IDL type, its topic, and a
// writer or reader with the row's QoS (topic_qos.hpp). The publisher and `ddmr monitor`
// create every entity through here. Not real-time safe.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>

#include "ddmr/telemetry/topics.hpp"

namespace ddmr::telemetry {

/// The fastddsgen type of a row (its name is the row's type_name; the unit tests hold it).
[[nodiscard]] eprosima::fastdds::dds::TypeSupport type_support(TopicId id);

/// Registers the row's type on `participant` (the publisher's), creates its topic and a
/// writer. `name`: the topic's name when it is not the row's (a ROS 2 topic in its robot's
/// namespace, ros2_namespace.hpp). Throws DdsError, also when the IDL type's name is not the
/// row's.
[[nodiscard]] eprosima::fastdds::dds::DataWriter* create_writer(
    eprosima::fastdds::dds::DomainParticipant& participant,
    eprosima::fastdds::dds::Publisher& publisher, TopicId id, const std::string& name = {});

/// The same for a reader (`participant` is the subscriber's).
[[nodiscard]] eprosima::fastdds::dds::DataReader* create_reader(
    eprosima::fastdds::dds::DomainParticipant& participant,
    eprosima::fastdds::dds::Subscriber& subscriber, TopicId id);

}  // namespace ddmr::telemetry
