#include "ddmr/telemetry/dds_monitor.hpp"

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetryPubSubTypes.h"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;

namespace {

DataReaderQos reader_qos(bool reliable, bool transient_local, int depth) {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  q.reliability().kind = reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  return q;
}

}  // namespace

struct DdsMonitor::Impl {
  DdsParticipant participant;
  std::string filter;
  Subscriber* subscriber = nullptr;
  DataReader* state = nullptr;
  DataReader* stats = nullptr;
  DataReader* events = nullptr;
  WaitSet waitset;

  Impl(const DdsConfig& c, std::string f) : participant(c, "ddmr monitor"), filter(std::move(f)) {
    subscriber = participant.get()->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
    if (subscriber == nullptr) {
      throw DdsError("cannot create a DDS subscriber");
    }
    state = make_reader(new RobotStatePubSubType(), kStateTopic, reader_qos(false, false, 64));
    stats = make_reader(new LoopStatsPubSubType(), kLoopStatsTopic, reader_qos(true, false, 8));
    events = make_reader(new EventPubSubType(), kEventsTopic, reader_qos(true, true, 32));
    for (DataReader* r : {state, stats, events}) {
      r->get_statuscondition().set_enabled_statuses(StatusMask::data_available());
      waitset.attach_condition(r->get_statuscondition());
    }
  }

  DataReader* make_reader(TopicDataType* type, const char* name, const DataReaderQos& qos) {
    TypeSupport support(type);
    DomainParticipant* p = participant.get();
    support.register_type(p);
    Topic* topic = p->create_topic(name, support.get_type_name(), TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      throw DdsError(std::string("cannot create DDS topic ") + name);
    }
    DataReader* r = subscriber->create_datareader(topic, qos);
    if (r == nullptr) {
      throw DdsError(std::string("cannot create a DDS reader for ") + name);
    }
    return r;
  }

  template <typename T>
  std::optional<T> take(DataReader* reader) {
    T sample;
    SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && (filter.empty() || sample.robot_id() == filter)) {
        return sample;
      }
    }
    return std::nullopt;
  }
};

DdsMonitor::DdsMonitor(const DdsConfig& config, std::string robot_filter)
    : impl_(std::make_unique<Impl>(config, std::move(robot_filter))) {}

DdsMonitor::~DdsMonitor() = default;

std::optional<RobotState> DdsMonitor::take_state() {
  return impl_->take<RobotState>(impl_->state);
}
std::optional<LoopStats> DdsMonitor::take_stats() {
  return impl_->take<LoopStats>(impl_->stats);
}
std::optional<Event> DdsMonitor::take_event() {
  return impl_->take<Event>(impl_->events);
}

bool DdsMonitor::wait(int timeout_ms) {
  ConditionSeq active;
  const eprosima::fastrtps::Duration_t timeout(
      timeout_ms / 1000, static_cast<std::uint32_t>(timeout_ms % 1000) * 1'000'000u);
  return impl_->waitset.wait(active, timeout) == ReturnCode_t::RETCODE_OK;
}

}  // namespace ddmr::telemetry
