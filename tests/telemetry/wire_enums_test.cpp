// The IDL enums (ddmr_telemetry.idl): each ddmr enumerator maps to the IDL one of the same
// meaning and reads back as the same word ddmr prints elsewhere (runtime's and hal's
// to_string), values from another version read as "?", and an enum is a 32-bit unsigned
// in CDR (the wire layout docs/telemetry.md describes).

#include "ddmr/telemetry/wire_enums.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "ddmr/telemetry/gen/ddmr_telemetryPubSubTypes.h"

namespace ddmr::telemetry {
namespace {

TEST(WireEnums, RunStateKeepsOrderAndWords) {
  using R = runtime::RunState;
  const std::pair<R, const char*> cases[] = {{R::kWaitingForSensor, "waiting"},
                                             {R::kTracking, "tracking"},
                                             {R::kHolding, "holding"},
                                             {R::kDone, "done"},
                                             {R::kFault, "fault"},
                                             {R::kPaused, "paused"},
                                             {R::kEStopped, "e-stopped"}};
  for (const auto& [s, word] : cases) {
    EXPECT_EQ(static_cast<unsigned>(to_wire(s)), static_cast<unsigned>(s));
    EXPECT_STREQ(to_string(to_wire(s)), word);
    EXPECT_EQ(run_state_to_wire(static_cast<std::uint8_t>(s)), to_wire(s));
  }
}

TEST(WireEnums, TheFinalSampleOfAStoppedRunReadsStopped) {
  runtime::StateSample s;
  s.run_state = static_cast<std::uint8_t>(runtime::RunState::kDone);
  EXPECT_EQ(run_state_to_wire(s), RUN_STATE_DONE);
  s.final = true;
  EXPECT_EQ(run_state_to_wire(s), RUN_STATE_DONE);  // completed
  s.stop_requested = true;
  EXPECT_EQ(run_state_to_wire(s), RUN_STATE_STOPPED);
  EXPECT_STREQ(to_string(RUN_STATE_STOPPED), "stopped");
  s.run_state = static_cast<std::uint8_t>(runtime::RunState::kFault);
  EXPECT_EQ(run_state_to_wire(s), RUN_STATE_FAULT);  // a fault stays a fault
}

TEST(WireEnums, EventKindWordsAreRuntimes) {
  for (unsigned k = 0; k <= 13; ++k) {
    const auto kind = static_cast<runtime::EventKind>(k);
    EXPECT_EQ(static_cast<unsigned>(to_wire(kind)), k);
    EXPECT_STREQ(to_string(to_wire(kind)), runtime::to_string(kind)) << k;
  }
}

TEST(WireEnums, LinkWordsAreHals) {
  for (unsigned h = 0; h <= 2; ++h) {
    const auto health = static_cast<hal::LinkHealth>(h);
    EXPECT_EQ(static_cast<unsigned>(to_wire(health)), h);
    EXPECT_EQ(std::string(to_string(to_wire(health))), hal::to_string(health));
  }
  for (unsigned s = 0; s <= 3; ++s) {
    const auto state = static_cast<hal::LinkState>(s);
    EXPECT_EQ(static_cast<unsigned>(to_wire(state)), s);
    EXPECT_STREQ(to_string(to_wire(state)), hal::to_string(state));
  }
}

TEST(WireEnums, UnknownValuesReadAsQuestionMark) {
  EXPECT_STREQ(to_string(static_cast<RunState>(8)), "?");
  EXPECT_STREQ(to_string(static_cast<LinkHealth>(3)), "?");
  EXPECT_STREQ(to_string(static_cast<EventKind>(14)), "?");
  EXPECT_STREQ(to_string(static_cast<LinkState>(4)), "?");
}

TEST(WireEnums, AnEnumIsAUint32InCdr) {
  Event e;
  e.robot_id("r");
  e.stamp_ns(0x0102030405060708ull);
  e.number(7);
  e.kind(EVENT_KIND_LINK_ERROR);
  e.command_number(0x11223344u);
  EventPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&e, &payload));
  // encapsulation(4) | robot_id: length 2, "r\0", pad to 8 | stamp_ns @8 | number @16 |
  // kind @20, 4 bytes little-endian | text: length 1, "\0" @24 | command_writer: 16 octets
  // @29 | pad to 4 | command_number @48
  const std::uint8_t* body = payload.data + 4;
  ASSERT_EQ(payload.length, 4u + 52u);
  EXPECT_EQ(body[48], 0x44);
  EXPECT_EQ(body[51], 0x11);
  EXPECT_EQ(body[16], 7);
  EXPECT_EQ(body[20], 8);
  EXPECT_EQ(body[21], 0);
  EXPECT_EQ(body[22], 0);
  EXPECT_EQ(body[23], 0);
  EXPECT_EQ(body[24], 1);  // the text's length follows the 4 bytes of kind
}

}  // namespace
}  // namespace ddmr::telemetry
