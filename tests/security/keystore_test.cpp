// The keystore's names and documents (lib/security), and what each role is granted
// (lib/telemetry topic_grants): checked against the topics table and the rules of
// docs/security.md, written out here.

#include "ddmr/security/keystore.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "ddmr/security/keystore_builder.hpp"
#include "ddmr/telemetry/topic_grants.hpp"
#include "ddmr/telemetry/topics.hpp"

namespace ddmr::security {
namespace {

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(Keystore, LayoutIsSros2s) {
  const EnclaveFiles f = enclave_files("/k", "pi");
  EXPECT_EQ(f.ca_cert, "/k/public/ca.cert.pem");
  EXPECT_EQ(f.ca_key, "/k/private/ca.key.pem");
  EXPECT_EQ(f.governance_p7s, "/k/enclaves/governance.p7s");
  EXPECT_EQ(f.cert, "/k/enclaves/pi/cert.pem");
  EXPECT_EQ(f.key, "/k/enclaves/pi/key.pem");
  EXPECT_EQ(f.permissions_p7s, "/k/enclaves/pi/permissions.p7s");
}

TEST(Keystore, EnclaveNames) {
  EXPECT_NO_THROW(check_enclave_name("robot-1_a.b"));
  EXPECT_THROW(check_enclave_name(""), std::invalid_argument);
  EXPECT_THROW(check_enclave_name(std::string(65, 'a')), std::invalid_argument);
  EXPECT_THROW(check_enclave_name("a/b"), std::invalid_argument);  // a path, a subject
  EXPECT_THROW(check_enclave_name("CN=x,O=y"), std::invalid_argument);
  EXPECT_THROW(check_enclave_name(".hidden"), std::invalid_argument);
  EXPECT_EQ(role_from_string("operator"), Role::kOperator);
  EXPECT_THROW((void)role_from_string("admin"), std::invalid_argument);
}

TEST(Keystore, GovernanceRefusesTheUnauthenticatedAndEncryptsEverything) {
  const std::string g = governance_xml();
  for (const char* rule :
       {"<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
        "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
        "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>",
        "<enable_read_access_control>true</enable_read_access_control>",
        "<enable_write_access_control>true</enable_write_access_control>"}) {
    EXPECT_NE(g.find(rule), std::string::npos) << rule;
  }
}

// SROS2's range, the one Cyclone DDS (rmw_cyclonedds) parses: above 230 it refuses the
// governance and makes no participant at all.
TEST(Keystore, DomainsAreSros2s) {
  const std::string range = "<id_range><min>0</min><max>230</max></id_range>";
  EXPECT_NE(governance_xml().find(range), std::string::npos);
  EXPECT_NE(
      permissions_xml("CN=m", "g", {}, "2026-01-01T00:00:00", "2027-01-01T00:00:00").find(range),
      std::string::npos);
  EXPECT_EQ(kMaxSecuredDomain, 230);
}

TEST(Keystore, PermissionsDenyByDefault) {
  const std::string p = permissions_xml("CN=m", "g", {{}, {"ddmr/events"}}, "2026-01-01T00:00:00",
                                        "2027-01-01T00:00:00");
  EXPECT_NE(p.find("<subject_name>CN=m</subject_name>"), std::string::npos);
  EXPECT_NE(p.find("<default>DENY</default>"), std::string::npos);
  EXPECT_EQ(p.find("<publish>"), std::string::npos);  // nothing granted: no publish rule
  EXPECT_NE(p.find("<subscribe>\n          <topics>\n            <topic>ddmr/events</topic>"),
            std::string::npos);
}

TEST(TopicGrants, EachRoleAsDocumented) {
  using telemetry::kTopics;
  using telemetry::TopicFamily;
  const TopicGrants robot = telemetry::topic_grants(Role::kRobot);
  const TopicGrants monitor = telemetry::topic_grants(Role::kMonitor);
  const TopicGrants op = telemetry::topic_grants(Role::kOperator);
  const std::string commands = "ddmr/commands";
  EXPECT_TRUE(monitor.publish.empty());
  EXPECT_EQ(op.publish, std::vector<std::string>{commands});
  EXPECT_FALSE(has(robot.publish, commands));
  EXPECT_TRUE(has(robot.subscribe, commands));
  EXPECT_TRUE(has(robot.subscribe, "ddmr/robot_state"));  // to see a duplicate robot id
  EXPECT_TRUE(has(robot.subscribe, "ddmr/events"));
  EXPECT_EQ(robot.subscribe.size(), 3u);
  for (const auto& t : kTopics) {
    const bool telemetry = t.family != TopicFamily::kOperator;
    EXPECT_EQ(has(robot.publish, t.name), telemetry) << t.name;
    EXPECT_EQ(has(monitor.subscribe, t.name), telemetry) << t.name;
    EXPECT_EQ(has(op.subscribe, t.name), telemetry) << t.name;
  }
}

}  // namespace
}  // namespace ddmr::security
