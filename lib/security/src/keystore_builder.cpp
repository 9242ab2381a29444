#include "ddmr/security/keystore_builder.hpp"

#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "ddmr/security/openssl.hpp"

namespace ddmr::security {
namespace fs = std::filesystem;

namespace {

void openssl(const std::string& file, const std::vector<std::string>& args) {
  const OpensslResult r = run_openssl(args);
  if (r.exit_code != 0) {
    std::string why = r.output;
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) {
      why.pop_back();
    }
    const auto nl = why.find('\n');
    throw KeystoreError(file, "openssl " + args.front() + " failed: " + why.substr(0, nl));
  }
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out.flush()) {
    throw KeystoreError(path, "cannot write");
  }
}

std::string utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// A relative symbolic link at `path` to `target`.
void link(const std::string& target, const std::string& path) {
  std::error_code ec;
  fs::create_symlink(target, path, ec);
  if (ec) {
    throw KeystoreError(path, "cannot link it to " + target + " (" + ec.message() + ")");
  }
}

void new_key(const std::string& path) {
  openssl(path, {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out",
                 path});
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
}

void sign(const EnclaveFiles& ks, const std::string& in, const std::string& out) {
  openssl(out, {"smime", "-sign", "-text", "-in", in, "-out", out, "-signer", ks.ca_cert, "-inkey",
                ks.ca_key});
}

std::string topics_block(const std::vector<std::string>& topics) {
  std::string s = "          <topics>\n";
  for (const auto& t : topics) {
    s += "            <topic>" + t + "</topic>\n";
  }
  return s + "          </topics>\n";
}

}  // namespace

std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- ddmr's governance (docs/security.md): every participant authenticated and allowed in,
     discovery, liveliness and data encrypted. Signed by the keystore's CA: governance.p7s. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>)" +
         std::to_string(kMaxSecuredDomain) + R"(</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(const std::string& subject, const std::string& grant,
                            const TopicGrants& grants, const std::string& not_before,
                            const std::string& not_after) {
  std::string rule;
  if (!grants.publish.empty()) {
    rule += "        <publish>\n" + topics_block(grants.publish) + "        </publish>\n";
  }
  if (!grants.subscribe.empty()) {
    rule += "        <subscribe>\n" + topics_block(grants.subscribe) + "        </subscribe>\n";
  }
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" +
         grant + R"(">
      <subject_name>)" +
         subject + R"(</subject_name>
      <validity>
        <not_before>)" +
         not_before + R"(</not_before>
        <not_after>)" +
         not_after + R"(</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>)" +
         std::to_string(kMaxSecuredDomain) + R"(</max></id_range>
        </domains>
)" + rule +
         R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

void create_keystore(const std::string& root, int days) {
  const EnclaveFiles ks = enclave_files(root, "");
  if (fs::exists(ks.ca_cert) || fs::exists(ks.ca_key)) {
    throw KeystoreError(ks.ca_cert, "a keystore is already there (not overwritten)");
  }
  for (const char* d : {"/public", "/private", "/enclaves"}) {
    fs::create_directories(root + d);
  }
  fs::permissions(root + "/private", fs::perms::owner_all);
  new_key(ks.ca_key);
  openssl(ks.ca_cert, {"req", "-new", "-x509", "-sha256", "-key", ks.ca_key, "-out", ks.ca_cert,
                       "-days", std::to_string(days), "-subj", "/CN=ddmr keystore CA"});
  write_file(ks.governance_xml, governance_xml());
  sign(ks, ks.governance_xml, ks.governance_p7s);
  // SROS2's names of the one CA, which `ros2 security` looks for in a keystore: relative
  // links, so that a copied keystore keeps them.
  for (const char* name : {"identity_ca", "permissions_ca"}) {
    link("ca.cert.pem", root + "/public/" + name + ".cert.pem");
    link("ca.key.pem", root + "/private/" + name + ".key.pem");
  }
}

void create_enclave(const std::string& root, const std::string& name, Role role,
                    const TopicGrants& grants, int days) {
  check_enclave_name(name);
  const EnclaveFiles e = enclave_files(root, name);
  if (!fs::exists(e.ca_cert) || !fs::exists(e.ca_key)) {
    throw KeystoreError(e.ca_cert, "no keystore here (run `ddmr keys create` first)");
  }
  if (fs::exists(e.dir)) {
    throw KeystoreError(e.dir, "the enclave exists (not overwritten)");
  }
  fs::create_directories(e.dir);
  new_key(e.key);
  const std::string csr = e.dir + "/cert.csr";
  openssl(csr, {"req", "-new", "-sha256", "-key", e.key, "-out", csr, "-subj", "/CN=" + name});
  std::mt19937_64 rng(std::random_device{}());
  std::ostringstream serial;
  serial << "0x" << std::hex << (rng() >> 1);
  openssl(e.cert, {"x509", "-req", "-sha256", "-in", csr, "-CA", e.ca_cert, "-CAkey", e.ca_key,
                   "-set_serial", serial.str(), "-days", std::to_string(days), "-out", e.cert});
  fs::remove(csr);
  const std::time_t now = std::time(nullptr);
  write_file(e.permissions_xml,
             permissions_xml("CN=" + name, std::string("ddmr_") + to_string(role) + "_" + name,
                             grants, utc(now - 3600), utc(now + std::time_t{86400} * days)));
  sign(e, e.permissions_xml, e.permissions_p7s);
  // What ROS 2's rmw layers load from the enclave's folder alone (SROS2 links them so).
  link("../../public/ca.cert.pem", e.dir + "/identity_ca.cert.pem");
  link("../../public/ca.cert.pem", e.dir + "/permissions_ca.cert.pem");
  link("../governance.p7s", e.dir + "/governance.p7s");
}

}  // namespace ddmr::security
