#include "ddmr/security/keystore.hpp"

namespace ddmr::security {

const char* to_string(Role r) noexcept {
  switch (r) {
    case Role::kRobot:
      return "robot";
    case Role::kMonitor:
      return "monitor";
    case Role::kOperator:
      return "operator";
  }
  return "?";
}

Role role_from_string(const std::string& word) {
  for (Role r : {Role::kRobot, Role::kMonitor, Role::kOperator}) {
    if (word == to_string(r)) {
      return r;
    }
  }
  throw std::invalid_argument("role '" + word + "': expected robot, monitor or operator");
}

EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave) {
  EnclaveFiles f;
  f.ca_cert = keystore + "/public/ca.cert.pem";
  f.ca_key = keystore + "/private/ca.key.pem";
  f.governance_xml = keystore + "/enclaves/governance.xml";
  f.governance_p7s = keystore + "/enclaves/governance.p7s";
  f.dir = keystore + "/enclaves/" + enclave;
  f.cert = f.dir + "/cert.pem";
  f.key = f.dir + "/key.pem";
  f.permissions_xml = f.dir + "/permissions.xml";
  f.permissions_p7s = f.dir + "/permissions.p7s";
  return f;
}

void check_enclave_name(const std::string& name) {
  if (name.empty() || name.size() > 64) {
    throw std::invalid_argument("enclave name '" + name + "': 1 to 64 characters");
  }
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok || (i == 0 && c == '.')) {
      throw std::invalid_argument("enclave name '" + name + "': character " + std::to_string(i) +
                                  ": only letters, digits, '-', '_' and '.' (not first)");
    }
  }
}

}  // namespace ddmr::security
