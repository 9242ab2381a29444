#include "ddmr/telemetry/dds_operator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <random>
#include <thread>

#include "ddmr/telemetry/command_reader.hpp"
#include "ddmr/telemetry/dds_participant.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"
#include "ddmr/telemetry/dds_topic.hpp"
#include "ddmr/telemetry/peer_identities.hpp"
#include "ddmr/telemetry/receive_boundary.hpp"
#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/telemetry/topic_qos.hpp"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct DdsOperator::Impl {
  // Before the participant: they outlive its callbacks.
  PeerIdentities peers;
  ReceiveBoundary boundary;
  DdsParticipant participant;
  std::string robot;
  Publisher* publisher = nullptr;
  Subscriber* subscriber = nullptr;
  DataWriter* commands = nullptr;
  DataReader* state = nullptr;
  DataReader* events = nullptr;
  std::uint32_t next_sequence;

  Impl(const DdsConfig& c, std::string r, std::function<void(const std::string&)> report)
      : peers(c.secured()),
        boundary(&peers, std::move(report)),
        participant(c, "ddmr ctl", &peers),
        robot(std::move(r)),
        next_sequence(std::random_device{}()) {
    DomainParticipant* p = participant.get();
    boundary.set_own_participant(p->guid().guidPrefix);
    // The addressed robot's partition: access control grants an operator per robot.
    publisher = p->create_publisher(publisher_qos(robot_partition(robot)));
    subscriber = p->create_subscriber(subscriber_qos(robot_partition(robot)));
    if (publisher == nullptr || subscriber == nullptr) {
      throw DdsError("cannot create a DDS publisher and subscriber");
    }
    try {
      commands = create_writer(*p, *publisher, TopicId::kCommands);
    } catch (const DdsError&) {
      if (!c.secured()) {
        throw;
      }
      throw DdsError("access control refused enclave '" + c.enclave + "' the writer of " +
                     topic(TopicId::kCommands).name + " (its permissions do not allow it)");
    }
    state = create_reader(*p, *subscriber, TopicId::kRobotState);
    events = create_reader(*p, *subscriber, TopicId::kEvents);
  }

  bool robot_seen() {
    RobotState s;
    SampleInfo info;
    bool seen = false;
    while (boundary.take(state, s, info)) {
      seen = seen || s.robot_id() == robot;
    }
    return seen;
  }

  // The robot's events reader matched the robot's writer: an acknowledgement sent after this
  // point reaches this process (events are reliable).
  [[nodiscard]] bool events_matched() const {
    SubscriptionMatchedStatus m;
    events->get_subscription_matched_status(m);
    return m.current_count > 0;
  }
};

DdsOperator::DdsOperator(const DdsConfig& config, std::string robot_id,
                         std::function<void(const std::string&)> on_rejected)
    : impl_(std::make_unique<Impl>(config, std::move(robot_id), std::move(on_rejected))) {}

DdsOperator::~DdsOperator() = default;

bool DdsOperator::wait_for_robot(int timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  bool seen = false;
  for (;;) {
    seen = seen || impl_->robot_seen();
    PublicationMatchedStatus matched;
    impl_->commands->get_publication_matched_status(matched);
    if (seen && matched.current_count > 0 && impl_->events_matched()) {
      return true;
    }
    if (Clock::now() > deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::uint32_t DdsOperator::send(runtime::OperatorCommandKind kind) {
  Command c;
  c.robot_id(impl_->robot);
  c.stamp_ns(wall_clock_ns());
  c.number(impl_->next_sequence++);
  c.kind(to_wire(kind));
  if (!impl_->commands->write(&c)) {
    throw DdsError(std::string("cannot write the ") + runtime::to_string(kind) + " command");
  }
  return c.number();
}

std::optional<Event> DdsOperator::wait_ack(std::uint32_t sequence, int timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  // The answer names the command by this process's writer and the number: an event whose
  // text merely contains "seq=N" (anyone's, on an unsecured domain) is not it.
  const auto& guid = impl_->commands->guid();
  std::array<std::uint8_t, 16> writer{};
  std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, writer.begin());
  std::copy(guid.entityId.value, guid.entityId.value + 4, writer.begin() + 12);
  Event e;
  SampleInfo info;
  for (;;) {
    while (impl_->boundary.take(impl_->events, e, info)) {
      if (e.robot_id() == impl_->robot &&
          (e.kind() == EVENT_KIND_COMMAND || e.kind() == EVENT_KIND_COMMAND_REFUSED) &&
          e.command_writer() == writer && e.command_number() == sequence) {
        return e;
      }
    }
    if (Clock::now() > deadline) {
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::uint64_t DdsOperator::rejected() const noexcept {
  return impl_->boundary.rejected();
}

}  // namespace ddmr::telemetry
