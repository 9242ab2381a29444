#include "ddmr/telemetry/dds_operator.hpp"

#include <chrono>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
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

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

struct DdsOperator::Impl {
  DdsParticipant participant;
  std::string robot;
  Publisher* publisher = nullptr;
  Subscriber* subscriber = nullptr;
  DataWriter* commands = nullptr;
  DataReader* state = nullptr;
  DataReader* events = nullptr;
  std::uint32_t next_sequence;

  Impl(const DdsConfig& c, std::string r)
      : participant(c, "ddmr ctl"), robot(std::move(r)), next_sequence(std::random_device{}()) {
    DomainParticipant* p = participant.get();
    publisher = p->create_publisher(PUBLISHER_QOS_DEFAULT);
    subscriber = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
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
    while (state->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      seen = seen || (info.valid_data && s.robot_id() == robot);
    }
    return seen;
  }
};

DdsOperator::DdsOperator(const DdsConfig& config, std::string robot_id)
    : impl_(std::make_unique<Impl>(config, std::move(robot_id))) {}

DdsOperator::~DdsOperator() = default;

bool DdsOperator::wait_for_robot(int timeout_ms) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  bool seen = false;
  for (;;) {
    seen = seen || impl_->robot_seen();
    PublicationMatchedStatus matched;
    impl_->commands->get_publication_matched_status(matched);
    if (seen && matched.current_count > 0) {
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
  const std::string tag = " seq=" + std::to_string(sequence) + " ";
  Event e;
  SampleInfo info;
  for (;;) {
    while (impl_->events->take_next_sample(&e, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && e.robot_id() == impl_->robot &&
          (e.kind() == EVENT_KIND_COMMAND || e.kind() == EVENT_KIND_COMMAND_REFUSED) &&
          e.text().find(tag) != std::string::npos) {
        return e;
      }
    }
    if (Clock::now() > deadline) {
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace ddmr::telemetry
