#include "ddmr/telemetry/dds_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;

DdsParticipant::DdsParticipant(const DdsConfig& config, const std::string& name,
                               DomainParticipantListener* listener) {
  if (config.domain_id < 0 || config.domain_id > 232) {
    throw DdsError("DDS domain id " + std::to_string(config.domain_id) + " is outside 0..232");
  }
  auto* factory = DomainParticipantFactory::get_instance();
  if (!config.profile_file.empty()) {
    if (factory->load_XML_profiles_file(config.profile_file) != ReturnCode_t::RETCODE_OK) {
      throw DdsError(config.profile_file + ": cannot load the Fast DDS XML profile");
    }
    participant_ = factory->create_participant_with_profile(
        static_cast<DomainId_t>(config.domain_id), config.participant_profile, listener,
        StatusMask::none());
    if (participant_ == nullptr) {
      throw DdsError(config.profile_file + ": no participant profile '" +
                     config.participant_profile + "' (or it cannot be created)");
    }
  } else {
    DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
    qos.name(name);
    participant_ = factory->create_participant(static_cast<DomainId_t>(config.domain_id), qos,
                                               listener, StatusMask::none());
    if (participant_ == nullptr) {
      throw DdsError("cannot create a DDS participant on domain " +
                     std::to_string(config.domain_id));
    }
  }
}

DdsParticipant::~DdsParticipant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace ddmr::telemetry
