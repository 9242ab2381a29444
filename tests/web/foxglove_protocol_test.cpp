// The Foxglove WebSocket protocol's messages against its spec (foxglove/ws-protocol,
// docs/spec.md): the binary layouts byte by byte, the JSON fields by name.

#include "ddmr/web/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ddmr::web {
namespace {

using nlohmann::json;

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionTimeThenPayload) {
  const std::vector<std::uint8_t> payload{0xAA, 0xBB};
  const std::string m = message_data(0x01020304u, 0x1122334455667788ull, payload);
  const std::string expected{"\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11\xAA\xBB", 15};
  EXPECT_EQ(m, expected);
}

TEST(FoxgloveProtocol, TimeIsOpcodeTwoThenNanoseconds) {
  EXPECT_EQ(time_message(0x0102030405060708ull),
            std::string("\x02\x08\x07\x06\x05\x04\x03\x02\x01", 9));
}

TEST(FoxgloveProtocol, ServerInfoOffersTimeOnly) {
  const json j = json::parse(server_info_message("ddmr", "123"));
  EXPECT_EQ(j["op"], "serverInfo");
  EXPECT_EQ(j["name"], "ddmr");
  EXPECT_EQ(j["capabilities"], json::array({"time"}));
  EXPECT_EQ(j["sessionId"], "123");
}

TEST(FoxgloveProtocol, AdvertiseAndUnadvertiseNameEveryField) {
  const std::vector<FoxgloveChannel> channels{
      {7, "/r/odom", "cdr", "nav_msgs/msg/Odometry", "ros2msg", "float64 x\n"}};
  const json a = json::parse(advertise_message(channels));
  EXPECT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), 1u);
  EXPECT_EQ(a["channels"][0], (json{{"id", 7},
                                    {"topic", "/r/odom"},
                                    {"encoding", "cdr"},
                                    {"schemaName", "nav_msgs/msg/Odometry"},
                                    {"schemaEncoding", "ros2msg"},
                                    {"schema", "float64 x\n"}}));
  const std::vector<std::uint32_t> ids{7, 8};
  EXPECT_EQ(json::parse(unadvertise_message(ids)),
            (json{{"op", "unadvertise"}, {"channelIds", {7, 8}}}));
  const json st = json::parse(status_message(2, "bad \xff byte"));
  EXPECT_EQ(st["op"], "status");
  EXPECT_EQ(st["level"], 2);
}

TEST(FoxgloveProtocol, SubscribeAndUnsubscribeAreRead) {
  const auto s = parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_TRUE(std::holds_alternative<FoxgloveSubscribe>(s));
  const auto& subs = std::get<FoxgloveSubscribe>(s).subscriptions;
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[1], (std::pair<std::uint32_t, std::uint32_t>{1, 5}));
  const auto u = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  ASSERT_TRUE(std::holds_alternative<FoxgloveUnsubscribe>(u));
  EXPECT_EQ(std::get<FoxgloveUnsubscribe>(u).subscription_ids, (std::vector<std::uint32_t>{0, 1}));
}

TEST(FoxgloveProtocol, EveryOtherOpIsUnsupportedAndBadInputMalformed) {
  const auto a = parse_client_message(R"({"op":"advertise","channels":[]})");
  ASSERT_TRUE(std::holds_alternative<FoxgloveUnsupported>(a));
  EXPECT_EQ(std::get<FoxgloveUnsupported>(a).op, "advertise");
  for (const char* bad : {"", "[]", "{}", R"({"op":1})", R"({"op":"subscribe"})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":["x"]})"}) {
    const auto m = parse_client_message(bad);
    ASSERT_TRUE(std::holds_alternative<FoxgloveMalformed>(m)) << bad;
    EXPECT_FALSE(std::get<FoxgloveMalformed>(m).why.empty());
  }
}

}  // namespace
}  // namespace ddmr::web
