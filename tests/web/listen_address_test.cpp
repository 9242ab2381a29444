#include "ddmr/web/listen_address.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ddmr::web {
namespace {

TEST(ListenAddress, APortAloneBindsThisHostOnly) {
  const ListenAddress a = parse_listen_address("8080");
  EXPECT_EQ(a.address, "127.0.0.1");
  EXPECT_EQ(a.port, 8080);
  EXPECT_EQ(parse_listen_address("0").port, 0);
}

TEST(ListenAddress, AnAddressIsUsedAsGiven) {
  EXPECT_EQ(parse_listen_address("0.0.0.0:80").address, "0.0.0.0");
  EXPECT_EQ(parse_listen_address("192.168.1.20:65535").port, 65535);
  const ListenAddress v6 = parse_listen_address("[::]:9000");
  EXPECT_EQ(v6.address, "::");
  EXPECT_EQ(v6.port, 9000);
  EXPECT_EQ(parse_listen_address("[::1]:1").address, "::1");
}

TEST(ListenAddress, BadInputIsRefusedWithItsCause) {
  const auto message = [](const char* text) {
    try {
      (void)parse_listen_address(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  for (const char* port : {"", "65536", "-1", "80x", "http", "127.0.0.1:", "1.2.3.4:99999"}) {
    EXPECT_NE(message(port).find("bad port"), std::string::npos) << port << ": " << message(port);
  }
  for (const char* addr : {"localhost:80", "1.2.3:80", "::1:80", "[1.2.3.4]:80", "[zz]:80"}) {
    EXPECT_NE(message(addr).find("address"), std::string::npos) << addr << ": " << message(addr);
  }
  EXPECT_NE(message("localhost:80").find("'localhost:80'"), std::string::npos);
}

}  // namespace
}  // namespace ddmr::web
