// web::FoxgloveServer over loopback with a Beast WebSocket client speaking
// foxglove.websocket.v1 (the official client's run is tests/foxglove/foxglove_monitor_test.js).

#include "ddmr/web/foxglove_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "../support/wait_until.hpp"

namespace ddmr::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

using test::wait_until;

FoxgloveServerConfig loopback(std::size_t depth = 1024) {
  FoxgloveServerConfig c;
  c.listen.address = "127.0.0.1";
  c.queue_depth = depth;
  c.idle_timeout = 60s;
  return c;
}

FoxgloveChannel channel(const std::string& topic) {
  return {0, topic, "cdr", "nav_msgs/msg/Path", "ros2msg", "float64 x\n"};
}

class Client {
 public:
  explicit Client(std::uint16_t port) {
    ws_.next_layer().connect({net::ip::make_address("127.0.0.1"), port});
    ws_.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
      req.set(http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    }));
    websocket::response_type res;
    ws_.handshake(res, "127.0.0.1:" + std::to_string(port), "/");
    protocol = std::string(res[http::field::sec_websocket_protocol]);
  }
  /// The next message (text: `text` true), or nothing after `limit`.
  std::optional<std::string> read(bool* text = nullptr, std::chrono::seconds limit = 30s) {
    beast::flat_buffer b;
    std::optional<beast::error_code> result;
    ws_.async_read(b, [&](beast::error_code ec, std::size_t) { result = ec; });
    ioc_.restart();
    ioc_.run_for(limit);
    if (!result) {
      ws_.next_layer().cancel();
      ioc_.restart();
      ioc_.run();
      return std::nullopt;
    }
    if (*result)
      return std::nullopt;
    if (text != nullptr)
      *text = ws_.got_text();
    return beast::buffers_to_string(b.data());
  }
  json read_json() {
    bool text = false;
    const auto m = read(&text);
    EXPECT_TRUE(m && text);
    return m ? json::parse(*m, nullptr, false) : json();
  }
  void send(const std::string& text) {
    ws_.text(true);
    ws_.write(net::buffer(text));
  }
  std::string protocol;

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_{ioc_};
};

std::string subscribe(std::uint32_t sub, std::uint32_t channel) {
  return json{{"op", "subscribe"}, {"subscriptions", {{{"id", sub}, {"channelId", channel}}}}}
      .dump();
}

TEST(FoxgloveServer, InfoAdvertiseSubscribeDataLatchedAndUnadvertise) {
  FoxgloveServer server(loopback());
  EXPECT_EQ(server.url(), "ws://127.0.0.1:" + std::to_string(server.port()));
  const auto ids = server.advertise({channel("/r/path"), channel("/r/odom")});
  ASSERT_EQ(ids.size(), 2u);
  const std::vector<std::uint8_t> path{1, 2, 3};
  server.publish_latched(ids[0], 42, path);
  Client c(server.port());
  EXPECT_EQ(c.protocol, "foxglove.websocket.v1");
  EXPECT_EQ(c.read_json()["op"], "serverInfo");
  const json a = c.read_json();
  ASSERT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), 2u);
  EXPECT_EQ(a["channels"][0]["topic"], "/r/path");
  c.send(subscribe(9, ids[0]));
  bool text = true;
  auto m = c.read(&text);  // the latched message, under subscription 9
  ASSERT_TRUE(m);
  EXPECT_FALSE(text);
  EXPECT_EQ(*m, message_data(9, 42, path));
  ASSERT_TRUE(wait_until(30s, [&] { return server.subscribed(ids[0]); }));
  EXPECT_FALSE(server.subscribed(ids[1]));
  const std::vector<std::uint8_t> odom{7};
  server.publish(ids[1], 43, odom);  // not subscribed: not sent
  server.publish(ids[0], 44, odom);
  m = c.read();
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, message_data(9, 44, odom));
  server.unadvertise(std::vector<std::uint32_t>{ids[0]});
  const json u = c.read_json();
  EXPECT_EQ(u, (json{{"op", "unadvertise"}, {"channelIds", {ids[0]}}}));
  EXPECT_FALSE(server.subscribed(ids[0]));
}

TEST(FoxgloveServer, ARequestItDoesNotServeGetsAnErrorStatus) {
  FoxgloveServer server(loopback());
  const auto ids = server.advertise({channel("/r/odom")});
  Client c(server.port());
  (void)c.read_json();
  (void)c.read_json();
  for (const std::string& bad :
       {std::string(R"({"op":"advertise","channels":[{"id":1,"topic":"/x"}]})"),
        std::string("not json"), subscribe(1, 999), subscribe(1, ids[0]), subscribe(1, ids[0])}) {
    c.send(bad);
  }
  std::vector<std::string> statuses;
  for (int i = 0; i < 4; ++i) {
    const json s = c.read_json();
    EXPECT_EQ(s["op"], "status");
    EXPECT_EQ(s["level"], 2);
    statuses.push_back(s["message"]);
  }
  EXPECT_NE(statuses[0].find("read-only"), std::string::npos) << statuses[0];
  EXPECT_NE(statuses[1].find("not understood"), std::string::npos) << statuses[1];
  EXPECT_NE(statuses[2].find("no channel 999"), std::string::npos) << statuses[2];
  EXPECT_NE(statuses[3].find("in use"), std::string::npos) << statuses[3];
}

TEST(FoxgloveServer, AClientThatNeverReadsNeverBlocksThePublisherItsDropsAreCounted) {
  constexpr std::size_t kDepth = 64;
  FoxgloveServer server(loopback(kDepth));
  const auto ids = server.advertise({channel("/r/odom")});
  Client stalled(server.port());
  (void)stalled.read_json();
  (void)stalled.read_json();
  stalled.send(subscribe(1, ids[0]));
  ASSERT_TRUE(wait_until(30s, [&] { return server.subscribed(ids[0]); }));
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    const std::vector<std::uint8_t> payload(64 * 1024, 0x55);
    for (int i = 0; i < 4000; ++i)  // 256 MB: far beyond any socket buffer
      server.publish(ids[0], static_cast<std::uint64_t>(i), payload);
    done = true;
  });
  ASSERT_TRUE(wait_until(60s, [&] { return done.load(); }))
      << "the publisher waited on a client that does not read";
  publisher.join();
  EXPECT_GT(server.stats().dropped, 2000u);
  EXPECT_EQ(server.stats().clients, 1u);
}

TEST(FoxgloveServer, APortInUseIsOneClearError) {
  FoxgloveServer first(loopback());
  FoxgloveServerConfig c = loopback();
  c.listen.port = first.port();
  try {
    FoxgloveServer second(c);
    FAIL();
  } catch (const WebError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ddmr::web
