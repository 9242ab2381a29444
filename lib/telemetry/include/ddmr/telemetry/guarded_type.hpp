#pragma once

// The boundary of every IDL type ddmr registers with Fast DDS: a fastddsgen type support
// whose serialise, deserialise and key calls never throw into Fast DDS. fastddsgen 2.x's code
// catches only Fast CDR's NotEnoughMemoryException, and not at all in getKey, so one sample
// from the network with a 256-byte robot id (the key buffer is sized for 255) or a bad
// encapsulation threw through Fast DDS's receive thread and aborted the process (exit 134).
// Here a sample that cannot be decoded is refused (false: Fast DDS drops it) and counted per
// type; a key longer than the IDL's bound is hashed as the DDS specification says (MD5 of
// its big-endian CDR, as the generated code does for every key of this size), so that it
// reaches the take loop, whose check (sample_check.hpp) rejects it with its sender named.
// Called on Fast DDS's threads; allocates only for an over-long key.

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/utils/md5.h>

#include <atomic>
#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <vector>

namespace ddmr::telemetry {

/// Samples of any guarded type that could not be decoded (malformed CDR), process-wide.
[[nodiscard]] std::uint64_t undecodable_samples() noexcept;
void count_undecodable_sample() noexcept;

template <typename Generated>
class GuardedType final : public Generated {
 public:
  using Sample = typename Generated::type;

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    try {
      return Generated::serialize(data, payload);
    } catch (...) {
      return false;  // the writer's write() fails: counted as dropped by the caller
    }
  }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      if (Generated::deserialize(payload, data)) {
        return true;
      }
    } catch (...) {
    }
    count_undecodable_sample();
    return false;
  }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override {
    try {
      if constexpr (requires(Sample & s) { s.robot_id(); }) {
        const Sample& s = *static_cast<const Sample*>(data);
        if (4 + s.robot_id().size() + 1 > Sample::getKeyMaxCdrSerializedSize()) {
          return long_key(s, handle);
        }
      }
      return Generated::getKey(data, handle, force_md5);
    } catch (...) {
      return false;
    }
  }

 private:
  // The key hash of a key over the IDL's bound: MD5 of the key's big-endian CDR.
  static bool long_key(const Sample& s, eprosima::fastrtps::rtps::InstanceHandle_t* handle) {
    std::vector<char> buffer(4 + s.robot_id().size() + 1 + 8);
    eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
    eprosima::fastcdr::Cdr ser(fast, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
    s.serializeKey(ser);
    MD5 md5;  // Fast DDS's (fastrtps/utils/md5.h), as the generated code uses it
    md5.init();
    md5.update(buffer.data(), static_cast<unsigned int>(ser.getSerializedDataLength()));
    md5.finalize();
    for (int i = 0; i < 16; ++i) {
      handle->value[i] = md5.digest[i];
    }
    return true;
  }
};

}  // namespace ddmr::telemetry
