#pragma once

// `ddmr keys`: makes a keystore (keystore.hpp) with Debian's openssl: ECDSA prime256v1 keys,
// X.509 certificates signed by the keystore's CA, and the governance and permissions
// documents signed by it as S/MIME (what Fast DDS's builtin Access-Permissions reads).

#include <string>
#include <vector>

#include "ddmr/security/keystore.hpp"

namespace ddmr::security {

/// The topics one enclave may publish and subscribe to (its permissions.xml).
struct TopicGrants {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// The CA, and the governance: join access control on, unauthenticated participants
/// refused, discovery, liveliness and data encrypted, on domains 0..kMaxSecuredDomain (230).
/// Refuses (throws KeystoreError) when `root` already holds a CA. `days`: the CA's validity.
void create_keystore(const std::string& root, int days);

/// An enclave: its key, its certificate (subject CN=<name>, signed by the CA) and its
/// permissions for `grants`, signed by the CA; valid `days` from now. Throws KeystoreError
/// (no keystore at `root`, the enclave exists, openssl failed).
void create_enclave(const std::string& root, const std::string& name, Role role,
                    const TopicGrants& grants, int days);

/// The documents, as written (for the tests and the docs).
[[nodiscard]] std::string governance_xml();
[[nodiscard]] std::string permissions_xml(const std::string& subject, const std::string& grant,
                                          const TopicGrants& grants, const std::string& not_before,
                                          const std::string& not_after);

}  // namespace ddmr::security
