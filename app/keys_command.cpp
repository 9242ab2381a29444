#include "keys_command.hpp"

#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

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
  std::string robot_id;             ///< --robot-id: the robot role's own id
  std::vector<std::string> robots;  ///< --robots A,B: an operator's robots (empty: all)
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
  enclave->add_option("--robot-id", opt->robot_id,
                      "robot: the id it publishes as (telemetry.robot_id); required, the only "
                      "one its permissions grant");
  enclave
      ->add_option("--robots", opt->robots,
                   "operator: the robots it may command, A,B,... (default: every robot)")
      ->delimiter(',');
  enclave->add_option("--keystore", opt->keystore, "The keystore's folder")->required();
  enclave->add_option("--days", opt->days, "Validity of the certificate and permissions")
      ->check(CLI::Range(-36500, 36500));
  enclave->callback([opt, &exit_code] {
    exit_code = keys_guarded("ddmr keys enclave", [&] {
      const security::Role role = security::role_from_string(opt->role);
      if (role == security::Role::kRobot && opt->robot_id.empty()) {
        throw security::KeystoreError(
            opt->enclave,
            "--role robot needs --robot-id ID: the permissions grant a robot one id "
            "(docs/security.md, \"Per-robot permissions\")");
      }
      if ((role != security::Role::kRobot && !opt->robot_id.empty()) ||
          (role != security::Role::kOperator && !opt->robots.empty())) {
        throw security::KeystoreError(
            opt->enclave, "--robot-id goes with --role robot, --robots with --role operator");
      }
      security::TopicGrants grants;
      try {
        grants = telemetry::topic_grants(role, {opt->robot_id, opt->robots});
      } catch (const std::invalid_argument& e) {
        throw security::KeystoreError(opt->enclave, e.what());
      }
      security::create_enclave(opt->keystore, opt->enclave, role, grants, opt->days);
      if (opt->days > 0) {
        (void)security::check_enclave(opt->keystore, opt->enclave);
      }
      std::string scope;
      if (role == security::Role::kRobot) {
        scope = ", robot " + opt->robot_id;
      } else if (role == security::Role::kOperator) {
        scope = opt->robots.empty() ? ", every robot" : ", robots ";
        for (std::size_t i = 0; i < opt->robots.size(); ++i) {
          scope += (i > 0 ? "," : "") + opt->robots[i];
        }
      }
      std::printf("enclave %s (%s%s): %s/enclaves/%s\n", opt->enclave.c_str(), opt->role.c_str(),
                  scope.c_str(), escaped_text(opt->keystore).c_str(), opt->enclave.c_str());
    });
  });
}

}  // namespace ddmr::app
