#pragma once

// Fail closed (docs/security.md): before a secured participant is created, every file of
// its enclave is checked, so that a broken keystore stops `ddmr run` and `ddmr monitor` with
// one line naming the file and the reason, never a fall-back to plain DDS.

#include <string>

#include "ddmr/security/keystore.hpp"

namespace ddmr::security {

/// Throws KeystoreError ("<file>: <reason>") at the first of: a file missing or unreadable;
/// the CA certificate or the enclave's certificate expired or not yet valid; the certificate
/// not signed by the keystore's CA; the key not the certificate's; the governance or the
/// permissions not signed by the CA. Runs openssl (not real-time safe: start-up only).
/// Returns the enclave's files.
EnclaveFiles check_enclave(const std::string& keystore, const std::string& enclave);

}  // namespace ddmr::security
