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
  TopicGrants grants;
  grants.subscribe.push_back({{"ddmr/events"}, {}});
  const std::string p =
      permissions_xml("CN=m", "g", grants, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(p.find("<subject_name>CN=m</subject_name>"), std::string::npos);
  EXPECT_NE(p.find("<default>DENY</default>"), std::string::npos);
  EXPECT_EQ(p.find("<publish>"), std::string::npos);  // nothing granted: no publish rule
  EXPECT_NE(p.find("<subscribe>\n          <topics>\n            <topic>ddmr/events</topic>"),
            std::string::npos);
}

// The topics of every criterion of `rules` whose partitions are exactly `partitions`.
std::vector<std::string> topics_in(const std::vector<TopicRule>& rules,
                                   const std::vector<std::string>& partitions) {
  std::vector<std::string> out;
  for (const TopicRule& r : rules) {
    if (r.partitions == partitions) {
      out.insert(out.end(), r.topics.begin(), r.topics.end());
    }
  }
  return out;
}

TEST(TopicGrants, EachRoleAsDocumented) {
  using telemetry::kTopics;
  using telemetry::TopicFamily;
  const TopicGrants robot = telemetry::topic_grants(Role::kRobot, {"r1", {}});
  const TopicGrants monitor = telemetry::topic_grants(Role::kMonitor);
  const TopicGrants op = telemetry::topic_grants(Role::kOperator);
  const std::string commands = "ddmr/commands";
  const std::vector<std::string> own{"ddmr_robot_r1"};
  const std::vector<std::string> all{"ddmr_robot_*"};
  const std::vector<std::string> none;
  EXPECT_TRUE(monitor.publish.empty());
  EXPECT_EQ(topics_in(op.publish, all), std::vector<std::string>{commands});
  EXPECT_EQ(op.publish.size(), 1u);
  EXPECT_FALSE(has(topics_in(robot.publish, own), commands));
  EXPECT_TRUE(has(topics_in(robot.subscribe, own), commands));
  EXPECT_TRUE(has(topics_in(robot.subscribe, own), "ddmr/robot_state"));  // a duplicate id
  EXPECT_TRUE(has(topics_in(robot.subscribe, own), "ddmr/events"));
  EXPECT_EQ(topics_in(robot.subscribe, own).size(), 3u);
  EXPECT_EQ(robot.subscribe.size(), 1u);  // nothing outside its own partition
  for (const auto& t : kTopics) {
    const bool ddmr = t.family == TopicFamily::kDdmr;
    const bool ros2 = t.family == TopicFamily::kRos2;
    EXPECT_EQ(has(topics_in(robot.publish, own), t.name), ddmr) << t.name;
    EXPECT_EQ(has(topics_in(monitor.subscribe, all), t.name), ddmr) << t.name;
    EXPECT_EQ(has(topics_in(op.subscribe, all), t.name), ddmr) << t.name;
    EXPECT_FALSE(ros2 && has(topics_in(robot.publish, none), t.name)) << t.name;
  }
  // The ROS 2 topics in the default partition: a robot its own namespace's, a monitor
  // every robot's (a pattern), as ROS 2 puts robots in namespaces.
  EXPECT_EQ(topics_in(robot.publish, none),
            (std::vector<std::string>{"rt/r1/odom", "rt/r1/reference_pose"}));
  EXPECT_EQ(topics_in(monitor.subscribe, none),
            (std::vector<std::string>{"rt/*/odom", "rt/*/reference_pose"}));
}

TEST(TopicGrants, ARobotPublishesRos2TopicsInItsNamespace) {
  // '-' is no ROS 2 name character: robot-01's namespace is robot_01.
  const TopicGrants robot = telemetry::topic_grants(Role::kRobot, {"robot-01", {}});
  EXPECT_EQ(topics_in(robot.publish, {}),
            (std::vector<std::string>{"rt/robot_01/odom", "rt/robot_01/reference_pose"}));
}

TEST(TopicGrants, AnOperatorOfSomeRobotsIsGrantedTheirPartitionsOnly) {
  const TopicGrants op = telemetry::topic_grants(Role::kOperator, {"", {"a", "b-2"}});
  const std::vector<std::string> ab{"ddmr_robot_a", "ddmr_robot_b-2"};
  EXPECT_EQ(topics_in(op.publish, ab), std::vector<std::string>{"ddmr/commands"});
  EXPECT_EQ(op.publish.size(), 1u);
  EXPECT_EQ(op.subscribe.size(), 1u);
  EXPECT_EQ(op.subscribe[0].partitions, ab);
}

TEST(TopicGrants, ARobotNeedsAValidId) {
  EXPECT_THROW((void)telemetry::topic_grants(Role::kRobot), std::invalid_argument);
  EXPECT_THROW((void)telemetry::topic_grants(Role::kRobot, {"r*", {}}), std::invalid_argument);
  EXPECT_THROW((void)telemetry::topic_grants(Role::kOperator, {"", {"a b"}}),
               std::invalid_argument);
}

TEST(Keystore, PermissionsNameThePartitionsOfEachCriterion) {
  const std::string p =
      permissions_xml("CN=r", "g", telemetry::topic_grants(Role::kRobot, {"r1", {}}),
                      "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(p.find("<topic>ddmr/robot_state</topic>\n            <topic>ddmr/loop_stats</topic>"),
            std::string::npos)
      << p;
  EXPECT_NE(p.find("<partitions>\n            <partition>ddmr_robot_r1</partition>\n"),
            std::string::npos)
      << p;
  EXPECT_EQ(p.find("ddmr_robot_*"), std::string::npos) << p;  // a robot is no wildcard
}

}  // namespace
}  // namespace ddmr::security
