#pragma once

// A topics-table row's QoS (topics.hpp) as Fast DDS writer and reader QoS: the only place
// where ddmr sets DDS QoS, so that the publisher and `ddmr monitor` always agree.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <string>

#include "ddmr/telemetry/topics.hpp"

namespace ddmr::telemetry {

/// A reliable writer waits at most this long for room in a reader's history, then the
/// write fails and the sample is counted as dropped: the telemetry thread never stalls.
inline constexpr std::int64_t kWriterMaxBlockingNs = 1'000'000;

/// The robots (instances) a reader holds at once: docs/fleet.md measured 32 on one host.
inline constexpr int kReaderMaxRobots = 1024;

/// A publisher's or subscriber's QoS: in `partition` (robot_partition.hpp), or in the default
/// partition when it is empty.
[[nodiscard]] eprosima::fastdds::dds::PublisherQos publisher_qos(const std::string& partition);
[[nodiscard]] eprosima::fastdds::dds::SubscriberQos subscriber_qos(const std::string& partition);

[[nodiscard]] eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicQos& qos);
/// With the row's reader depth.
[[nodiscard]] eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicQos& qos);

}  // namespace ddmr::telemetry
