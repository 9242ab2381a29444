#pragma once

// A Fast DDS DomainParticipant on a domain, from an XML profile when one is given.
// Not real-time safe: the telemetry thread and `ddmr monitor` own it.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <stdexcept>
#include <string>

#include "ddmr/telemetry/dds_config.hpp"

namespace ddmr::telemetry {

class DdsError : public std::runtime_error {
 public:
  explicit DdsError(const std::string& what) : std::runtime_error(what) {}
};

/// Security is configured but the keystore cannot be used (a file missing, unreadable,
/// expired, not signed by the CA, a key not its certificate's) or Fast DDS refused it: the
/// caller must not start (exit 2), and never falls back to plain DDS.
class DdsSecurityError : public DdsError {
 public:
  explicit DdsSecurityError(const std::string& what) : DdsError(what) {}
};

class DdsParticipant {
 public:
  /// Throws DdsError when the profile cannot be loaded or the participant not created, and
  /// DdsSecurityError when config.secured() and the enclave fails its checks. Secured, the
  /// participant uses UDPv4 only (shared memory off) and is named "ddmr" (no robot id in
  /// the discovery data, which DDS Security leaves in clear).
  /// `listener` (may be null; must outlive this) hears of every discovered participant.
  explicit DdsParticipant(const DdsConfig& config, const std::string& name,
                          eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant* get() const noexcept {
    return participant_;
  }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace ddmr::telemetry
