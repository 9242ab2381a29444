#include "ddmr/web/same_origin.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ddmr::web {
namespace {

const std::vector<std::string> kNames{"robot-7", "robot-7.local"};

TEST(SameOrigin, AddressesLocalhostAndTheMachinesOwnNamesAreThisServer) {
  EXPECT_TRUE(host_is_ours("127.0.0.1:8080", 8080, kNames));
  EXPECT_TRUE(host_is_ours("192.168.1.20:8080", 8080, kNames));
  EXPECT_TRUE(host_is_ours("[::1]:8080", 8080, kNames));
  EXPECT_TRUE(host_is_ours("localhost:8080", 8080, kNames));
  EXPECT_TRUE(host_is_ours("LocalHost:8080", 8080, kNames));
  EXPECT_TRUE(host_is_ours("robot-7.local:8080", 8080, kNames));
  EXPECT_TRUE(host_is_ours("10.0.0.2", 80, kNames)) << "no port is port 80";
  EXPECT_TRUE(host_is_ours("[fe80::1]", 80, kNames));
}

// A rebinding attack reaches this server under the attacker's own name; a wrong port is
// another server's page.
TEST(SameOrigin, OtherNamesAndPortsAreNot) {
  EXPECT_FALSE(host_is_ours("attacker.example:8080", 8080, kNames));
  EXPECT_FALSE(host_is_ours("127.0.0.1.attacker.example:8080", 8080, kNames));
  EXPECT_FALSE(host_is_ours("robot-77:8080", 8080, kNames));
  EXPECT_FALSE(host_is_ours("127.0.0.1:8081", 8080, kNames));
  EXPECT_FALSE(host_is_ours("127.0.0.1", 8080, kNames));
  EXPECT_FALSE(host_is_ours("127.0.0.1:", 8080, kNames));
  EXPECT_FALSE(host_is_ours("127.0.0.1:80x", 80, kNames));
  EXPECT_FALSE(host_is_ours("[::1", 8080, kNames));
  EXPECT_FALSE(host_is_ours("[1.2.3.4]:8080", 8080, kNames));
  EXPECT_FALSE(host_is_ours("", 80, kNames));
  EXPECT_FALSE(host_is_ours("robot-7:8080", 8080, {})) << "no names known: literals only";
}

TEST(SameOrigin, AWebSocketFromAnotherSitesPageIsRefused) {
  EXPECT_TRUE(origin_is_ours("http://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_TRUE(origin_is_ours("http://Robot-7.local:8080", "robot-7.local:8080"));
  EXPECT_TRUE(origin_is_ours("", "127.0.0.1:8080")) << "not a browser";
  EXPECT_FALSE(origin_is_ours("http://attacker.example", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_is_ours("https://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_is_ours("http://127.0.0.1:8081", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_is_ours("null", "127.0.0.1:8080")) << "a sandboxed or file: page";
}

TEST(SameOrigin, ThisMachinesNamesIncludeItsMdnsName) {
  const auto names = own_host_names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[1], names[0] + ".local");
}

}  // namespace
}  // namespace ddmr::web
