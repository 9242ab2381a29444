#include "ddmr/telemetry/peer_identities.hpp"

#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <openssl/evp.h>
#include <openssl/x509.h>

#include <cstring>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

#include "ddmr/telemetry/robot_partition.hpp"
#include "ddmr/text/untrusted_text.hpp"

namespace ddmr::telemetry {

using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

namespace {

// "/CN=alice/O=ddmr" as OpenSSL's X509_NAME, each value a UTF8String as `openssl req`
// (string_mask utf8only) and `ddmr keys` make them; null if it is not unambiguous.
std::unique_ptr<X509_NAME, decltype(&X509_NAME_free)> parse_oneline(const std::string& s) {
  std::unique_ptr<X509_NAME, decltype(&X509_NAME_free)> name(nullptr, &X509_NAME_free);
  if (s.empty() || s.front() != '/' || !text::is_plain(s)) {
    return name;
  }
  name.reset(X509_NAME_new());
  std::size_t at = 1;
  while (name && at <= s.size()) {
    const std::size_t end = std::min(s.find('/', at), s.size());
    const std::string part = s.substr(at, end - at);
    const std::size_t eq = part.find('=');
    if (eq == std::string::npos || eq == 0 || part.find('=', eq + 1) != std::string::npos ||
        X509_NAME_add_entry_by_txt(name.get(), part.substr(0, eq).c_str(), MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(part.c_str() + eq + 1),
                                   static_cast<int>(part.size() - eq - 1), -1, 0) != 1) {
      name.reset();
    }
    at = end + 1;
  }
  return name;
}

}  // namespace

bool subject_matches_guid(const std::string& subject, const GuidPrefix_t& prefix) {
  const auto name = parse_oneline(subject);
  if (!name) {
    return false;
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (X509_NAME_digest(name.get(), EVP_sha256(), md, &length) != 1 || length < 6) {
    return false;
  }
  // As PKIDH's adjust_participant_key: the prefix's bits 1..47 are the digest's bits 0..46.
  md[5] &= 0xFE;
  const unsigned char* p = prefix.value;
  const unsigned char bits[6] = {
      static_cast<unsigned char>((p[0] << 1) | (p[1] >> 7)),
      static_cast<unsigned char>((p[1] << 1) | (p[2] >> 7)),
      static_cast<unsigned char>((p[2] << 1) | (p[3] >> 7)),
      static_cast<unsigned char>((p[3] << 1) | (p[4] >> 7)),
      static_cast<unsigned char>((p[4] << 1) | (p[5] >> 7)),
      static_cast<unsigned char>(p[5] << 1),
  };
  return (p[0] & 0x80) != 0 && std::memcmp(md, bits, 6) == 0;
}

std::string PeerIdentities::name_for(bool secured, const GuidPrefix_t& prefix,
                                     const std::string& declared_subject,
                                     const std::string& participant_name) {
  if (!secured) {
    return "unauthenticated: " + text::escaped(participant_name, 96);
  }
  if (!declared_subject.empty() && subject_matches_guid(declared_subject, prefix)) {
    return text::escaped(declared_subject, 128);
  }
  std::ostringstream guid;
  guid << prefix;
  return "authenticated participant " + guid.str() +
         (declared_subject.empty() ? " (no subject declared)"
                                   : " (its declared subject is not its certificate's)");
}

void PeerIdentities::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                              ParticipantDiscoveryInfo&& info) {
  const auto prefix = info.info.m_guid.guidPrefix;
  if (info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
      info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    std::lock_guard lock(mutex_);
    names_.erase(prefix);
    for (auto it = writer_partitions_.begin(); it != writer_partitions_.end();) {
      it = it->first.guidPrefix == prefix ? writer_partitions_.erase(it) : std::next(it);
    }
    return;
  }
  std::string declared;
  for (const auto& p : info.info.identity_token_.properties()) {
    if (p.name() == "dds.cert.sn") {
      declared = p.value();
    }
  }
  std::string name = name_for(secured_, prefix, declared, info.info.m_participantName.c_str());
  std::lock_guard lock(mutex_);
  names_[prefix] = std::move(name);
}

void PeerIdentities::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                            eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
  const auto guid = info.info.guid();
  std::lock_guard lock(mutex_);
  if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) {
    writer_partitions_.erase(guid);
    return;
  }
  if (writer_partitions_.size() >= kWritersMax && writer_partitions_.count(guid) == 0) {
    return;
  }
  writer_partitions_[guid] = info.info.m_qos.m_partition.names();
}

bool PeerIdentities::writer_may_publish(const eprosima::fastrtps::rtps::GUID_t& writer,
                                        const std::string& robot_id) const {
  std::lock_guard lock(mutex_);
  const auto it = writer_partitions_.find(writer);
  return it != writer_partitions_.end() && partitions_grant(it->second, robot_id);
}

std::string PeerIdentities::of(const GuidPrefix_t& prefix) const {
  std::lock_guard lock(mutex_);
  const auto it = names_.find(prefix);
  return it == names_.end() ? "unknown participant" : it->second;
}

std::size_t PeerIdentities::discovered() const {
  std::lock_guard lock(mutex_);
  return names_.size();
}

}  // namespace ddmr::telemetry
