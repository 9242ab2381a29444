#include "keys_command.hpp"

#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "ddmr/security/enclave_check.hpp"
#include "ddmr/security/keystore_builder.hpp"
#include "ddmr/telemetry/topic_grants.hpp"
#include "exit_codes.hpp"

namespace ddmr::app {
namespace {

struct KeysOptions {
  std::string keystore;
  std::string enclave;
  std::string role;
  int days = 365;
};

int keys_guarded(const char* who, const std::function<void()>& body) {
  return guarded(who, [&] {
    try {
      body();
      return kExitOk;
    } catch (const security::KeystoreError& e) {
      std::cerr << who << ": " << escaped_text(e.what()) << "\n";
      return kExitConfig;
    }
  });
}

}  // namespace

void add_keys_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<KeysOptions>();
  CLI::App* keys = app.add_subcommand("keys",
                                      "DDS Security keystore: a CA and one enclave per "
                                      "robot, monitor or operator (docs/security.md)");
  keys->require_subcommand(1);
  CLI::App* create = keys->add_subcommand(
      "create",
      "A new keystore (SROS2's layout, domains 0..230): the CA (ECDSA prime256v1) and the "
      "signed governance");
  create->add_option("--keystore", opt->keystore, "The keystore's folder")->required();
  create->add_option("--days", opt->days, "Validity of the CA")->check(CLI::Range(1, 36500));
  create->callback([opt, &exit_code] {
    exit_code = keys_guarded("ddmr keys create", [&] {
      security::create_keystore(opt->keystore, opt->days);
      std::printf("keystore %s: CA %s/public/ca.cert.pem, governance signed (domains 0..%d)\n",
                  escaped_text(opt->keystore).c_str(), escaped_text(opt->keystore).c_str(),
                  security::kMaxSecuredDomain);
    });
  });
  CLI::App* enclave = keys->add_subcommand(
      "enclave", "An identity (key, certificate signed by the CA) and its signed permissions");
  enclave->add_option("name", opt->enclave, "The enclave: its certificate's subject is CN=NAME")
      ->required();
  enclave->add_option("--role", opt->role, "What it may do")
      ->required()
      ->check(CLI::IsMember({"robot", "monitor", "operator"}));
  enclave->add_option("--keystore", opt->keystore, "The keystore's folder")->required();
  enclave->add_option("--days", opt->days, "Validity of the certificate and permissions")
      ->check(CLI::Range(-36500, 36500));
  enclave->callback([opt, &exit_code] {
    exit_code = keys_guarded("ddmr keys enclave", [&] {
      const security::Role role = security::role_from_string(opt->role);
      security::create_enclave(opt->keystore, opt->enclave, role, telemetry::topic_grants(role),
                               opt->days);
      if (opt->days > 0) {
        (void)security::check_enclave(opt->keystore, opt->enclave);
      }
      std::printf("enclave %s (%s): %s/enclaves/%s\n", opt->enclave.c_str(), opt->role.c_str(),
                  escaped_text(opt->keystore).c_str(), opt->enclave.c_str());
    });
  });
}

}  // namespace ddmr::app
