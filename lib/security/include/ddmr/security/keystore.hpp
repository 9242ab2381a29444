#pragma once

// A DDS Security keystore laid out as SROS2 lays it out (docs/security.md):
//
//   public/ca.cert.pem        the one CA: identities and permissions
//   private/ca.key.pem        its key (keep it off the robots)
//   enclaves/governance.xml   + governance.p7s, signed by the CA
//   enclaves/<name>/cert.pem  key.pem  permissions.xml  permissions.p7s
//
// and SROS2's links to the one CA and the governance, which ROS 2 tools and rmw layers load:
// public/{identity,permissions}_ca.cert.pem, private/{identity,permissions}_ca.key.pem,
// enclaves/<name>/{identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s}.
//
// One enclave per participant identity (a robot, a monitor, an operator).

#include <stdexcept>
#include <string>

namespace ddmr::security {

/// The DDS domains a keystore's governance and permissions admit: 0..230, as SROS2's
/// (Cyclone DDS, so rmw_cyclonedds, refuses a governance with a domain above 230). A
/// secured participant on 231 or 232 is refused before it exists (docs/security.md).
inline constexpr int kMaxSecuredDomain = 230;

/// What an enclave may do (its permissions.xml): a robot publishes its topics and reads
/// the commands (and the robot states and events, to see a duplicate id); a monitor reads only; an
/// operator reads and commands.
enum class Role { kRobot, kMonitor, kOperator };

[[nodiscard]] const char* to_string(Role r) noexcept;  ///< "robot", "monitor", "operator"
/// Throws std::invalid_argument for another word.
[[nodiscard]] Role role_from_string(const std::string& word);

/// A keystore problem, as one line: "<file>: <reason>".
class KeystoreError : public std::runtime_error {
 public:
  KeystoreError(const std::string& file, const std::string& reason)
      : std::runtime_error(file + ": " + reason) {}
};

/// The files of a keystore and of one of its enclaves. Plain paths; nothing is checked.
struct EnclaveFiles {
  std::string ca_cert, ca_key, governance_xml, governance_p7s;
  std::string dir, cert, key, permissions_xml, permissions_p7s;
};

[[nodiscard]] EnclaveFiles enclave_files(const std::string& keystore, const std::string& enclave);

/// Enclave names (and so certificate subjects): 1..64 of letters, digits, '-', '_', '.'.
/// Throws std::invalid_argument naming the offending character.
void check_enclave_name(const std::string& name);

}  // namespace ddmr::security
