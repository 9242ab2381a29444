// libFuzzer target for what a ddmr process does with a sample from the network: Fast DDS
// hands the received payload to the type support's deserialize, the key path hashes the
// decoded key, and the receive boundary checks it. Built once per received type, selected
// by DDMR_FUZZ_SAMPLE (RobotState, LoopStats, Event, Command); scripts/fuzz builds and runs
// each. Invariants: nothing throws out of the type support (an exception that escaped would
// abort Fast DDS's receive thread: libFuzzer reports it as a crash), no sanitizer report, and
// a decoded sample that passes its check has the key the generated code gives it and
// re-serialises to bytes that decode to the same sample.

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "ddmr/telemetry/gen/ddmr_telemetryPubSubTypes.h"
#include "ddmr/telemetry/guarded_type.hpp"
#include "ddmr/telemetry/sample_check.hpp"

#ifndef DDMR_FUZZ_SAMPLE
#error "define DDMR_FUZZ_SAMPLE: RobotState, LoopStats, Event or Command"
#endif
#define DDMR_CAT2(a, b) a##b
#define DDMR_CAT(a, b) DDMR_CAT2(a, b)

namespace {

using namespace ddmr::telemetry;
using Sample = DDMR_FUZZ_SAMPLE;
using Generated = DDMR_CAT(DDMR_FUZZ_SAMPLE, PubSubType);
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

constexpr std::uint64_t kNow = 1'766'300'000'000'000'000ull;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20)) {
    return 0;
  }
  static GuardedType<Generated> type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) {
    std::memcpy(payload.data, data, size);
  }
  payload.length = static_cast<std::uint32_t>(size);
  Sample sample;
  if (!type.deserialize(&payload, &sample)) {
    return 0;
  }
  InstanceHandle_t key;
  const bool keyed = type.getKey(&sample, &key, false);
  if (!sample_problem(sample, kNow).empty()) {
    return 0;
  }
  // An accepted sample: its key is the generated code's, and it survives a round trip.
  Generated plain;
  InstanceHandle_t plain_key;
  if (!keyed || !plain.getKey(&sample, &plain_key, false) || !(key == plain_key)) {
    std::abort();
  }
  SerializedPayload_t again(type.getSerializedSizeProvider(&sample)() + 8);
  Sample back;
  if (!type.serialize(&sample, &again) || !type.deserialize(&again, &back) || !(back == sample)) {
    std::abort();
  }
  return 0;
}
