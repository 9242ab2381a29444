#pragma once

// Who each discovered participant is, by its GUID prefix: the subject of its identity
// certificate when DDS Security authenticated it (the PKI-DH identity token's dds.cert.sn),
// else its self-declared participant name, marked unauthenticated. The robot names the
// sender of each operator command by it. Fast DDS calls it on its own threads: guarded by
// a mutex (never the control thread's).

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <map>
#include <mutex>
#include <string>

namespace ddmr::telemetry {

class PeerIdentities final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

  /// The identity of the participant with `prefix`; "unknown participant" if not discovered.
  [[nodiscard]] std::string of(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const;
  /// The participants discovered and not gone.
  [[nodiscard]] std::size_t discovered() const;

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> names_;
};

}  // namespace ddmr::telemetry
