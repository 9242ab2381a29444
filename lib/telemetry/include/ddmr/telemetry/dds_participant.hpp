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

class DdsParticipant {
 public:
  /// Throws DdsError when the profile cannot be loaded or the participant not created.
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
