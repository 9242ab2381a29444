#include "ddmr/telemetry/dds_participant.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>  // and IPLocator
#include <fastdds/rtps/common/Property.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <memory>

#include "ddmr/scenario/discovery_server.hpp"
#include "ddmr/security/enclave_check.hpp"
#include "ddmr/security/keystore.hpp"

namespace ddmr::telemetry {

using namespace eprosima::fastdds::dds;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

namespace {

std::string file_uri(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).string();
}

// What only the keystore may set on a secured participant: every DDS Security property
// (ddmr's own are all of them). Fast DDS 2.9's plugins read the first property of a name
// (PropertyPolicyHelper::find_property), so a profile's would win over ddmr's, appended
// after it: another CA, another governance, behind a fail-closed check of the keystore.
bool security_property(const std::string& name) {
  return name.rfind("dds.sec.", 0) == 0;
}

// The first DDS Security property (or binary property) of `qos`, empty when none.
std::string first_security_property(const DomainParticipantQos& qos) {
  for (const auto& p : qos.properties().properties()) {
    if (security_property(p.name())) {
      return p.name();
    }
  }
  for (const auto& p : qos.properties().binary_properties()) {
    if (security_property(p.name())) {
      return p.name() + " (binary)";
    }
  }
  return {};
}

void refuse_security_property(const std::string& file, const std::string& property) {
  throw DdsSecurityError(file + ": sets " + property +
                         ": a profile may not change DDS Security on a secured participant "
                         "(the keystore, telemetry.security or --keystore, sets it all)");
}

// The XML files Fast DDS 2.9 loads by itself (XMLProfileManager::loadDefaultXMLFile): the
// file named by FASTRTPS_DEFAULT_PROFILES_FILE, then DEFAULT_FASTRTPS_PROFILES.xml in the
// working directory unless SKIP_DEFAULT_XML_FILE=1. Their participant profile marked
// is_default_profile shapes the factory's default QoS, the base of every profile's QoS.
std::string default_profile_files() {
  std::string files;
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      env != nullptr && env[0] != '\0') {
    files = std::string(env) + " (FASTRTPS_DEFAULT_PROFILES_FILE)";
  }
  const char* skip = std::getenv("SKIP_DEFAULT_XML_FILE");
  std::error_code ec;
  if (!(skip != nullptr && skip[0] == '1') &&
      std::filesystem::exists("DEFAULT_FASTRTPS_PROFILES.xml", ec)) {
    files += std::string(files.empty() ? "" : " or ") +
             file_uri("DEFAULT_FASTRTPS_PROFILES.xml").substr(7) +
             " (Fast DDS's default profile in the working directory)";
  }
  return files.empty() ? std::string("Fast DDS's default participant profile") : files;
}

// Sets `name` to `value` as the only property of that name.
void set_only(eprosima::fastrtps::rtps::PropertySeq& props, const std::string& name,
              const std::string& value) {
  props.erase(
      std::remove_if(props.begin(), props.end(), [&](const auto& p) { return p.name() == name; }),
      props.end());
  props.emplace_back(name, value);
}

// The builtin plugins of DDS Security 1.1 as Fast DDS 2.9 names them: PKI-DH
// authentication, Access-Permissions, AES-GCM-GMAC.
void secure(DomainParticipantQos& qos, const security::EnclaveFiles& f, const std::string& source) {
  auto& props = qos.properties().properties();
  const std::pair<const char*, std::string> set[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(f.ca_cert)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(f.cert)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file_uri(f.key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(f.ca_cert)},
      {"dds.sec.access.builtin.Access-Permissions.governance", file_uri(f.governance_p7s)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file_uri(f.permissions_p7s)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : set) {
    set_only(props, name, value);
  }
  // Shared memory off: every byte goes through the (encrypted) UDP path, the one the packet
  // capture test watches.
  auto& t = qos.transport();
  if (t.use_builtin_transports) {
    t.use_builtin_transports = false;
    t.user_transports.push_back(std::make_shared<UDPv4TransportDescriptor>());
  }
  auto& user = t.user_transports;
  user.erase(std::remove_if(user.begin(), user.end(),
                            [](const auto& d) {
                              return std::dynamic_pointer_cast<SharedMemTransportDescriptor>(d) !=
                                     nullptr;
                            }),
             user.end());
  if (user.empty()) {
    throw DdsSecurityError(source +
                           ": no UDP transport left once shared memory is off (DDS "
                           "Security needs one)");
  }
}

// A client of the Discovery Server with id 0 at `address`: it announces itself to the server
// only, and learns from it the peers whose topics match (no multicast discovery).
void use_discovery_server(DomainParticipantQos& qos, const std::string& address) {
  std::string why;
  const auto a = scenario::parse_discovery_server(address, why);
  if (!a) {
    throw DdsError("discovery server " + why);
  }
  namespace rtps = eprosima::fastrtps::rtps;
  rtps::RemoteServerAttributes server;
  if (!rtps::get_server_client_default_guidPrefix(0, server.guidPrefix)) {
    throw DdsError("no GUID prefix for Discovery Server id 0");
  }
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(locator, a->ipv4[0], a->ipv4[1], a->ipv4[2], a->ipv4[3]);
  rtps::IPLocator::setPhysicalPort(locator, a->port);
  server.metatrafficUnicastLocatorList.push_back(locator);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
}

}  // namespace

DdsParticipant::DdsParticipant(const DdsConfig& config, const std::string& name,
                               DomainParticipantListener* listener) {
  if (config.domain_id < 0 || config.domain_id > 232) {
    throw DdsError("DDS domain id " + std::to_string(config.domain_id) + " is outside 0..232");
  }
  if (config.secured() && config.domain_id > security::kMaxSecuredDomain) {
    // The keystore's governance and permissions admit 0..230, as SROS2's do (Cyclone DDS
    // refuses a governance beyond 230): a participant there would not be admitted.
    throw DdsSecurityError("DDS domain id " + std::to_string(config.domain_id) + " is outside 0.." +
                           std::to_string(security::kMaxSecuredDomain) +
                           ", the domains a keystore's governance and permissions admit "
                           "(docs/security.md)");
  }
  const char* env_server = std::getenv("ROS_DISCOVERY_SERVER");
  if (config.secured() &&
      (!config.discovery_server.empty() || (env_server != nullptr && env_server[0] != '\0'))) {
    // Fast DDS 2.9 makes a participant a client when ROS_DISCOVERY_SERVER is set (and its
    // discovery is simple); its Discovery Server cannot be secured. Refused, not ignored.
    throw DdsSecurityError(std::string("Fast DDS 2.9's Discovery Server cannot be combined with "
                                       "DDS Security: ") +
                           (config.discovery_server.empty() ? "unset ROS_DISCOVERY_SERVER"
                                                            : "drop the discovery server") +
                           " or the keystore (docs/security.md)");
  }
  security::EnclaveFiles enclave;
  if (config.secured()) {
    try {
      enclave = security::check_enclave(config.keystore, config.enclave);
    } catch (const security::KeystoreError& e) {
      throw DdsSecurityError(e.what());
    }
  }
  auto* factory = DomainParticipantFactory::get_instance();
  // The default profiles now, not at the first create_participant: whether they are under a
  // profile's QoS no longer depends on whether a participant was created before.
  (void)factory->load_profiles();
  if (config.secured()) {
    const std::string p = first_security_property(factory->get_default_participant_qos());
    if (!p.empty()) {
      refuse_security_property(default_profile_files(), p);
    }
  }
  DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
  if (!config.profile_file.empty()) {
    if (factory->load_XML_profiles_file(config.profile_file) != ReturnCode_t::RETCODE_OK) {
      throw DdsError(config.profile_file + ": cannot load the Fast DDS XML profile");
    }
    if (factory->get_participant_qos_from_profile(config.participant_profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw DdsError(config.profile_file + ": no participant profile '" +
                     config.participant_profile + "'");
    }
  }
  if (config.secured()) {
    const std::string p = first_security_property(qos);
    if (!p.empty()) {
      refuse_security_property(config.profile_file, p);
    }
  }
  qos.name(config.secured() ? "ddmr" : name);
  if (!config.discovery_server.empty()) {
    use_discovery_server(qos, config.discovery_server);
  }
  if (config.secured()) {
    secure(
        qos, enclave,
        config.profile_file.empty() ? std::string("the default transports") : config.profile_file);
  }
  participant_ = factory->create_participant(static_cast<DomainId_t>(config.domain_id), qos,
                                             listener, StatusMask::none());
  if (participant_ == nullptr) {
    if (config.secured()) {
      throw DdsSecurityError(enclave.dir + ": Fast DDS's security plugins refused the enclave");
    }
    throw DdsError((config.profile_file.empty() ? std::string() : config.profile_file + ": ") +
                   "cannot create a DDS participant on domain " + std::to_string(config.domain_id));
  }
}

DdsParticipant::~DdsParticipant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace ddmr::telemetry
