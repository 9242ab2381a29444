#pragma once

// The one way a ddmr process takes samples from a DDS reader: each sample is checked
// (sample_check.hpp) before it is returned, a rejected one is counted and reported once per
// sending participant, named by its identity (PeerIdentities: the authenticated certificate
// subject on a secured domain), and nothing Fast DDS, Fast CDR or the generated types throw
// leaves the take. Used by the robot's command reader and duplicate-id look, `ddmr monitor`
// (both views) and `ddmr ctl`. Not real-time safe; safe to call from several threads.

#include <fastdds/rtps/common/Guid.h>

#include <atomic>
#include <cstdint>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "ddmr/telemetry/peer_identities.hpp"
#include "ddmr/telemetry/sample_check.hpp"

namespace ddmr::telemetry {

/// CLOCK_REALTIME in ns (dds_telemetry.hpp has the same for the publisher's stamps).
[[nodiscard]] std::uint64_t receiver_wall_clock_ns() noexcept;

class ReceiveBoundary {
 public:
  /// The senders whose first rejection is reported; beyond, rejections are only counted.
  static constexpr std::size_t kReportedSendersMax = 1024;
  /// Samples one take() call looks at before it returns false (a flood cannot hold it).
  static constexpr int kSamplesPerTakeMax = 4096;

  /// `peers` names the senders (null: by GUID only); `report` receives one escaped line per
  /// sending participant's first rejection (null: nothing reported, only counted).
  explicit ReceiveBoundary(const PeerIdentities* peers = nullptr,
                           std::function<void(const std::string&)> report = {})
      : peers_(peers), report_(std::move(report)) {}

  /// The next sample of `reader` that passes its check, into `sample` and `info`; false when
  /// none is left (or kSamplesPerTakeMax were rejected). Never throws.
  template <typename T>
  bool take(eprosima::fastdds::dds::DataReader* reader, T& sample,
            eprosima::fastdds::dds::SampleInfo& info) noexcept {
    using eprosima::fastrtps::types::ReturnCode_t;
    for (int looked = 0; looked < kSamplesPerTakeMax; ++looked) {
      ReturnCode_t rc = ReturnCode_t::RETCODE_ERROR;
      try {
        rc = reader->take_next_sample(&sample, &info);
      } catch (...) {
        take_errors_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      if (rc == ReturnCode_t::RETCODE_NO_DATA) {
        return false;
      }
      if (rc != ReturnCode_t::RETCODE_OK) {
        take_errors_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      if (!info.valid_data) {
        continue;  // a dispose or unregister: no data to check or use
      }
      if (check(reader, problem(sample, info), info)) {
        return true;
      }
    }
    return false;
  }

  /// Samples written by this participant (`own`) are believed without the partition check
  /// (a participant's own writers are not "discovered"). Call before the first take.
  void set_own_participant(const eprosima::fastrtps::rtps::GuidPrefix_t& own) noexcept {
    own_ = own;
  }

  /// Samples rejected by their check, and those no type could decode (process-wide).
  [[nodiscard]] std::uint64_t rejected() const noexcept;
  /// Takes that failed inside Fast DDS (an error code or an exception).
  [[nodiscard]] std::uint64_t take_errors() const noexcept {
    return take_errors_.load(std::memory_order_relaxed);
  }
  /// The report of the newest first rejection (for a status view); empty if none.
  [[nodiscard]] std::string last_report() const;

 private:
  // The sample's check, then whether its writer may speak for its robot id.
  template <typename T>
  std::string problem(const T& sample, const eprosima::fastdds::dds::SampleInfo& info) noexcept {
    try {
      std::string why = sample_problem(sample, receiver_wall_clock_ns());
      const auto& writer = info.sample_identity.writer_guid();
      if (why.empty() && peers_ != nullptr && writer.guidPrefix != own_ &&
          !peers_->writer_may_publish(writer, sample.robot_id())) {
        why = "robot_id: its writer does not publish in robot " + sample.robot_id() +
              "'s partition (docs/security.md, \"Per-robot permissions\")";
      }
      return why;
    } catch (...) {
      return "cannot be checked";
    }
  }
  // True when `why` is empty; else counts and reports the rejection. Never throws.
  bool check(eprosima::fastdds::dds::DataReader* reader, const std::string& why,
             const eprosima::fastdds::dds::SampleInfo& info) noexcept;

  const PeerIdentities* peers_;
  eprosima::fastrtps::rtps::GuidPrefix_t own_;
  std::function<void(const std::string&)> report_;
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> take_errors_{0};
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> reported_;
  std::string last_report_;
};

}  // namespace ddmr::telemetry
