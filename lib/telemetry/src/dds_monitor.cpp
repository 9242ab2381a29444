#include "ddmr/telemetry/dds_monitor.hpp"

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_topic.hpp"
#include "ddmr/telemetry/peer_identities.hpp"
#include "ddmr/telemetry/receive_boundary.hpp"
#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/telemetry/topic_qos.hpp"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;

struct DdsMonitor::Impl {
  // Before the participant: they outlive its callbacks.
  PeerIdentities peers;
  ReceiveBoundary boundary;
  DdsParticipant participant;
  std::string filter;
  Subscriber* subscriber = nullptr;
  DataReader* state = nullptr;
  DataReader* stats = nullptr;
  DataReader* events = nullptr;
  WaitSet waitset;

  Impl(const DdsConfig& c, std::string f, std::function<void(const std::string&)> report)
      : peers(c.secured()),
        boundary(&peers, std::move(report)),
        participant(c, "ddmr monitor", &peers),
        filter(std::move(f)) {
    DomainParticipant* p = participant.get();
    boundary.set_own_participant(p->guid().guidPrefix);
    subscriber = p->create_subscriber(
        subscriber_qos(filter.empty() ? std::string(kAllRobotsPartition) : robot_partition(filter)));
    if (subscriber == nullptr) {
      throw DdsError("cannot create a DDS subscriber");
    }
    state = create_reader(*p, *subscriber, TopicId::kRobotState);
    stats = create_reader(*p, *subscriber, TopicId::kLoopStats);
    events = create_reader(*p, *subscriber, TopicId::kEvents);
    for (DataReader* r : {state, stats, events}) {
      r->get_statuscondition().set_enabled_statuses(StatusMask::data_available());
      waitset.attach_condition(r->get_statuscondition());
    }
  }

  template <typename T>
  std::optional<T> take(DataReader* reader) {
    T sample;
    SampleInfo info;
    while (boundary.take(reader, sample, info)) {
      if (filter.empty() || sample.robot_id() == filter) {
        return sample;
      }
    }
    return std::nullopt;
  }
};

DdsMonitor::DdsMonitor(const DdsConfig& config, std::string robot_filter,
                       std::function<void(const std::string&)> on_rejected)
    : impl_(std::make_unique<Impl>(config, std::move(robot_filter), std::move(on_rejected))) {}

std::uint64_t DdsMonitor::rejected() const noexcept {
  return impl_->boundary.rejected();
}

std::string DdsMonitor::last_rejection() const {
  return impl_->boundary.last_report();
}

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

int DdsMonitor::matched_writers() const {
  int n = 0;
  for (DataReader* r : {impl_->state, impl_->stats, impl_->events}) {
    SubscriptionMatchedStatus s;
    r->get_subscription_matched_status(s);
    n += s.total_count;
  }
  return n;
}

bool DdsMonitor::wait(int timeout_ms) {
  ConditionSeq active;
  const eprosima::fastrtps::Duration_t timeout(
      timeout_ms / 1000, static_cast<std::uint32_t>(timeout_ms % 1000) * 1'000'000u);
  return impl_->waitset.wait(active, timeout) == ReturnCode_t::RETCODE_OK;
}

}  // namespace ddmr::telemetry
