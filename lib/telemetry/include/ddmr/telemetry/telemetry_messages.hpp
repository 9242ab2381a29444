#pragma once

// ddmr's state, loop statistics and events as the IDL's messages (ddmr_telemetry.idl): one
// filling for what DDS publishes and what an MCAP recording stores (lib/recording). The
// robot_id is the caller's to set (it is set once on a reused message). Not real-time safe
// (strings): the telemetry thread's.

#include <cstdint>
#include <string>

#include "ddmr/runtime/loop_report.hpp"
#include "ddmr/runtime/state_sample.hpp"
#include "ddmr/runtime/telemetry_sink.hpp"
#include "ddmr/telemetry/gen/ddmr_telemetry.h"

namespace ddmr::telemetry {

/// Every field of RobotState but robot_id, from a state sample; `progress` is 0..1.
void fill_robot_state(const runtime::StateSample& s, double progress, std::uint64_t stamp_ns,
                      RobotState& m);

/// Every field of LoopStats but robot_id; `dds_drops` and `rejected` are the DDS side's.
void fill_loop_stats(const runtime::LoopReport& r, std::uint64_t stamp_ns, std::uint64_t dds_drops,
                     std::uint64_t rejected, LoopStats& m);

/// Every field of Event but robot_id; `answered`, when not null, is the command it answers.
void fill_event(runtime::EventKind kind, const std::string& text,
                const runtime::CommandOutcome* answered, std::uint64_t stamp_ns,
                std::uint32_t number, Event& m);

}  // namespace ddmr::telemetry
