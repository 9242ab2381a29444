#include "ddmr/telemetry/peer_identities.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>

namespace ddmr::telemetry {

using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

void PeerIdentities::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                              ParticipantDiscoveryInfo&& info) {
  const auto prefix = info.info.m_guid.guidPrefix;
  std::lock_guard lock(mutex_);
  if (info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
      info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    names_.erase(prefix);
    return;
  }
  std::string name;
#if HAVE_SECURITY
  for (const auto& p : info.info.identity_token_.properties()) {
    if (p.name() == "dds.cert.sn") {
      name = p.value();
    }
  }
#endif
  if (name.empty()) {
    name = "unauthenticated: " + std::string(info.info.m_participantName.c_str());
  }
  names_[prefix] = name;
}

std::string PeerIdentities::of(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const {
  std::lock_guard lock(mutex_);
  const auto it = names_.find(prefix);
  return it == names_.end() ? "unknown participant" : it->second;
}

std::size_t PeerIdentities::discovered() const {
  std::lock_guard lock(mutex_);
  return names_.size();
}

}  // namespace ddmr::telemetry
