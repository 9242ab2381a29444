#include "ddmr/telemetry/command_reader.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>

#include <algorithm>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "ddmr/rt/monotonic_clock.hpp"
#include "ddmr/telemetry/dds_telemetry.hpp"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;
using runtime::OperatorCommandKind;

bool from_wire(CommandKind wire, OperatorCommandKind& out) noexcept {
  switch (wire) {
    case COMMAND_KIND_PAUSE:
      out = OperatorCommandKind::kPause;
      return true;
    case COMMAND_KIND_RESUME:
      out = OperatorCommandKind::kResume;
      return true;
    case COMMAND_KIND_STOP:
      out = OperatorCommandKind::kStop;
      return true;
    case COMMAND_KIND_ESTOP:
      out = OperatorCommandKind::kEStop;
      return true;
    case COMMAND_KIND_RESET:
      out = OperatorCommandKind::kReset;
      return true;
    case COMMAND_KIND_HEARTBEAT:
      out = OperatorCommandKind::kHeartbeat;
      return true;
  }
  return false;
}

CommandKind to_wire(OperatorCommandKind k) noexcept {
  switch (k) {
    case OperatorCommandKind::kPause:
      return COMMAND_KIND_PAUSE;
    case OperatorCommandKind::kResume:
      return COMMAND_KIND_RESUME;
    case OperatorCommandKind::kStop:
      return COMMAND_KIND_STOP;
    case OperatorCommandKind::kEStop:
      return COMMAND_KIND_ESTOP;
    case OperatorCommandKind::kReset:
      return COMMAND_KIND_RESET;
    case OperatorCommandKind::kHeartbeat:
    case OperatorCommandKind::kUnknown:  // never sent: ddmr ctl has no such action
      return COMMAND_KIND_HEARTBEAT;
  }
  return COMMAND_KIND_HEARTBEAT;
}

void CommandReader::on_data_available(DataReader* reader) noexcept {
  try {
    std::lock_guard lock(producer_);
    Command sample;
    SampleInfo info;
    while (boundary_.take(reader, sample, info)) {
      if (sample.robot_id() != robot_id_) {
        continue;
      }
      runtime::OperatorCommand c;
      c.arrival_ns = rt::monotonic_ns();
      c.arrival_wall_ns = wall_clock_ns();
      c.sequence = sample.number();
      c.authenticated = secured_;
      const auto& guid = info.sample_identity.writer_guid();
      std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, c.writer_guid.begin());
      std::copy(guid.entityId.value, guid.entityId.value + 4, c.writer_guid.begin() + 12);
      if (!from_wire(sample.kind(), c.kind)) {
        c.kind = OperatorCommandKind::kUnknown;  // never guessed at: refused in its answer
      }
      const std::string who = peers_.of(guid.guidPrefix);  // escaped
      const std::size_t n = std::min(who.size(), sizeof c.sender - 1);
      who.copy(c.sender, n);
      c.sender[n] = '\0';
      (void)queue_.try_push(c);
    }
  } catch (...) {
    // Out of memory or a failed lock on Fast DDS's thread: the commands still queued in the
    // reader are taken at the next notification; nothing escapes into Fast DDS.
  }
}

}  // namespace ddmr::telemetry
