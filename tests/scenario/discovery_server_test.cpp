#include "ddmr/scenario/discovery_server.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ddmr::scenario {
namespace {

TEST(DiscoveryServer, ParsesDottedIpv4AndPort) {
  std::string why;
  const auto a = parse_discovery_server("192.168.1.10:11811", why);
  ASSERT_TRUE(a) << why;
  EXPECT_EQ(a->ipv4, (std::array<std::uint8_t, 4>{192, 168, 1, 10}));
  EXPECT_EQ(a->port, 11811);
  const auto b = parse_discovery_server("127.0.0.1:65535", why);
  ASSERT_TRUE(b) << why;
  EXPECT_EQ(b->port, 65535);
}

TEST(DiscoveryServer, RefusesWhatAClientCannotReach) {
  const std::pair<const char*, const char*> bad[] = {
      {"127.0.0.1", "expected IPV4:PORT"},
      {"localhost:11811", "dotted IPv4 address"},
      {"127.0.0:11811", "dotted IPv4 address"},
      {"127.0.0.1.5:11811", "dotted IPv4 address"},
      {"256.0.0.1:11811", "dotted IPv4 address"},
      {"127.0.0.1:0", "port must be 1..65535"},
      {"127.0.0.1:65536", "port must be 1..65535"},
      {"127.0.0.1:", "port must be 1..65535"},
      {"127.0.0.1:11811x", "port must be 1..65535"},
      {"0.0.0.0:11811", "where a server listens"},
      {"", "expected IPV4:PORT"},
  };
  for (const auto& [text, why_part] : bad) {
    std::string why;
    EXPECT_FALSE(parse_discovery_server(text, why)) << text;
    EXPECT_NE(why.find(why_part), std::string::npos) << text << ": " << why;
  }
}

}  // namespace
}  // namespace ddmr::scenario
