#pragma once

// Who each discovered participant is, by its GUID prefix. On a secured domain (DDS Security,
// no unauthenticated participants admitted) every participant passed PKI-DH authentication,
// and the handshake bound its GUID to its certificate: bits 1..47 of the GUID prefix are the
// first 47 bits of SHA-256 over the certificate subject's DER (DDS Security 1.1, 9.3.3; Fast
// DDS checks it in PKIDH's handshake, "Bad participant_key's 47bits"). The subject a
// participant declares in its identity token (`dds.cert.sn`, clear text, which Fast DDS 2.9
// does not compare with the certificate) is believed only when its hash matches the GUID;
// otherwise the participant is named by its GUID as an authenticated peer whose subject is
// not known. On an unsecured domain the participant's own name is shown, marked
// unauthenticated. Every name is escaped (ddmr/text). Fast DDS calls it on its own threads:
// guarded by a mutex (never the control thread's).

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace ddmr::telemetry {

/// Whether `subject` (OpenSSL's one-line form, "/CN=alice", as in dds.cert.sn) is the subject
/// whose SHA-256 bits 1..47 of `prefix` carry. False for a subject that cannot be re-encoded
/// unambiguously (a '/' or '\' inside a value, a non-ASCII byte).
[[nodiscard]] bool subject_matches_guid(const std::string& subject,
                                        const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

class PeerIdentities final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// `secured`: the participant is on a DDS Security domain that admits only authenticated
  /// participants.
  explicit PeerIdentities(bool secured = false) : secured_(secured) {}

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  /// Records each remote writer's partitions. Fast DDS calls it when it adds the writer's
  /// proxy, before it pairs the writer with a local reader, so a sample is never taken
  /// before its writer is known here.
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  /// Whether the writer `writer` may publish samples of `robot_id` (robot_partition.hpp):
  /// it publishes in that robot's partition. False for a writer not discovered.
  [[nodiscard]] bool writer_may_publish(const eprosima::fastrtps::rtps::GUID_t& writer,
                                        const std::string& robot_id) const;
  /// The writers known, at most kWritersMax (beyond, new writers are not recorded and so
  /// not believed).
  static constexpr std::size_t kWritersMax = 65536;

  /// The identity of the participant with `prefix` (escaped); "unknown participant" if not
  /// discovered.
  [[nodiscard]] std::string of(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const;
  /// The participants discovered and not gone.
  [[nodiscard]] std::size_t discovered() const;

  /// The name for a participant with this GUID prefix, declared subject and participant name.
  [[nodiscard]] static std::string name_for(bool secured,
                                            const eprosima::fastrtps::rtps::GuidPrefix_t& prefix,
                                            const std::string& declared_subject,
                                            const std::string& participant_name);

 private:
  bool secured_;
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> names_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::vector<std::string>> writer_partitions_;
};

}  // namespace ddmr::telemetry
