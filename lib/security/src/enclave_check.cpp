#include "ddmr/security/enclave_check.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "ddmr/security/openssl.hpp"

namespace ddmr::security {
namespace {

void check_readable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw KeystoreError(path, "missing");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw KeystoreError(path, std::string("unreadable (") + std::strerror(errno) + ")");
  }
  char c;
  in.read(&c, 1);
  if (in.bad() || (in.fail() && !in.eof())) {
    throw KeystoreError(path, std::string("unreadable (") + std::strerror(errno) + ")");
  }
  if (in.gcount() == 0) {
    throw KeystoreError(path, "empty");
  }
}

/// The first line of openssl's output that says what went wrong.
std::string why(const OpensslResult& r) {
  std::string first;
  std::size_t start = 0;
  while (start < r.output.size()) {
    const std::size_t end = r.output.find('\n', start);
    std::string line = r.output.substr(start, end == std::string::npos ? end : end - start);
    if (line.find("error") != std::string::npos || line.find("failure") != std::string::npos) {
      return line;
    }
    if (first.empty()) {
      first = line;
    }
    if (end == std::string::npos) {
      break;
    }
    start = end + 1;
  }
  return first;
}

void check_validity(const std::string& cert) {
  const OpensslResult r = run_openssl({"x509", "-in", cert, "-noout", "-checkend", "0"});
  if (r.exit_code == 1 && r.output.find("will expire") != std::string::npos) {
    throw KeystoreError(cert, "expired");
  }
  if (r.exit_code != 0) {
    throw KeystoreError(cert, "not a PEM certificate (" + why(r) + ")");
  }
}

void check_signed_document(const std::string& p7s, const std::string& ca) {
  const OpensslResult r =
      run_openssl({"smime", "-verify", "-text", "-in", p7s, "-CAfile", ca, "-out", "/dev/null"});
  if (r.exit_code != 0) {
    throw KeystoreError(p7s, "not signed by the keystore's CA " + ca + " (" + why(r) + ")");
  }
}

}  // namespace

EnclaveFiles check_enclave(const std::string& keystore, const std::string& enclave) {
  const EnclaveFiles f = enclave_files(keystore, enclave);
  for (const std::string* p :
       {&f.ca_cert, &f.governance_p7s, &f.cert, &f.key, &f.permissions_p7s}) {
    check_readable(*p);
  }
  check_validity(f.ca_cert);
  check_validity(f.cert);
  const OpensslResult v = run_openssl({"verify", "-CAfile", f.ca_cert, f.cert});
  if (v.exit_code != 0) {
    const std::string w = why(v);
    if (w.find("not yet valid") != std::string::npos) {
      throw KeystoreError(f.cert, "not yet valid");
    }
    throw KeystoreError(f.cert, "not signed by the keystore's CA " + f.ca_cert + " (" + w + ")");
  }
  const OpensslResult key_pub = run_openssl({"pkey", "-in", f.key, "-pubout"});
  if (key_pub.exit_code != 0) {
    throw KeystoreError(f.key, "not a PEM private key (" + why(key_pub) + ")");
  }
  const OpensslResult cert_pub = run_openssl({"x509", "-in", f.cert, "-noout", "-pubkey"});
  if (cert_pub.exit_code != 0 || cert_pub.output != key_pub.output) {
    throw KeystoreError(f.key, "does not match the certificate " + f.cert);
  }
  check_signed_document(f.governance_p7s, f.ca_cert);
  check_signed_document(f.permissions_p7s, f.ca_cert);
  return f;
}

}  // namespace ddmr::security
