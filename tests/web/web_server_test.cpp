#include "ddmr/web/web_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../support/wait_until.hpp"

namespace ddmr::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

using test::wait_until;

WebServerConfig loopback(std::size_t depth = 256, std::chrono::milliseconds idle = 60s) {
  WebServerConfig c;
  c.listen.address = "127.0.0.1";
  c.listen.port = 0;
  c.queue_depth = depth;
  c.idle_timeout = idle;
  return c;
}

struct Reply {
  unsigned status = 0;
  std::string content_type;
  std::string body;
};

Reply request(std::uint16_t port, http::verb verb, const std::string& target,
              const std::vector<std::pair<std::string, std::string>>& headers = {}) {
  net::io_context ioc;
  tcp::socket s(ioc);
  s.connect({net::ip::make_address("127.0.0.1"), port});
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  req.keep_alive(false);  // before the headers: a handshake's "Connection: Upgrade" stays
  for (const auto& [name, value] : headers) {
    req.set(name, value);
  }
  http::write(s, req);
  beast::flat_buffer b;
  http::response<http::string_body> res;
  http::read(s, b, res);
  return {res.result_int(), std::string(res[http::field::content_type]), res.body()};
}

std::string source_file(const std::string& path) {
  std::ifstream in(std::string(DDMR_SOURCE_DIR) + "/" + path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A WebSocket client on its own io_context; every wait has a deadline.
class Client {
 public:
  explicit Client(std::uint16_t port) {
    ws_.next_layer().connect({net::ip::make_address("127.0.0.1"), port});
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws");
  }
  /// The next message, or nothing after `limit` or on an error.
  std::optional<std::string> read(std::chrono::seconds limit = 30s) {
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
    if (*result) {
      return std::nullopt;
    }
    return beast::buffers_to_string(b.data());
  }
  websocket::stream<tcp::socket>& ws() { return ws_; }

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_{ioc_};
};

std::uint64_t welcome_next(WebServer& server, const std::vector<std::string>& first = {}) {
  std::vector<std::uint64_t> fresh;
  EXPECT_TRUE(wait_until(30s, [&] { return !(fresh = server.take_new_clients()).empty(); }));
  EXPECT_EQ(fresh.size(), 1u);
  server.welcome(fresh.front(), first);
  return fresh.front();
}

TEST(WebServer, ServesThePageItsFilesAndTheJsonItIsGiven) {
  WebServer server(loopback(), monitor_assets());
  ASSERT_NE(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");

  const Reply page = request(server.port(), http::verb::get, "/");
  EXPECT_EQ(page.status, 200u);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, source_file("lib/web/assets/index.html"));
  EXPECT_EQ(request(server.port(), http::verb::get, "/index.html").body, page.body);
  const Reply js = request(server.port(), http::verb::get, "/monitor.js?v=1");
  EXPECT_EQ(js.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(js.body, source_file("lib/web/assets/monitor.js"));
  const Reply css = request(server.port(), http::verb::get, "/monitor.css");
  EXPECT_EQ(css.content_type, "text/css; charset=utf-8");
  EXPECT_EQ(css.body, source_file("lib/web/assets/monitor.css"));

  EXPECT_EQ(request(server.port(), http::verb::get, "/api/robots").status, 404u);
  server.set_json("/api/robots", R"({"robots":[]})");
  const Reply api = request(server.port(), http::verb::get, "/api/robots");
  EXPECT_EQ(api.status, 200u);
  EXPECT_EQ(api.content_type, "application/json");
  EXPECT_EQ(api.body, R"({"robots":[]})");

  EXPECT_EQ(request(server.port(), http::verb::get, "/etc/passwd").status, 404u);
  EXPECT_EQ(request(server.port(), http::verb::get, "/../CMakeLists.txt").status, 404u);
  EXPECT_EQ(request(server.port(), http::verb::post, "/").status, 405u);  // read-only
  EXPECT_EQ(request(server.port(), http::verb::get, "/ws").status, 426u);
}

TEST(WebServer, ANewClientGetsItsWelcomeFirstThenTheBroadcastsInOrder) {
  WebServer server(loopback(), monitor_assets());
  Client client(server.port());
  std::vector<std::uint64_t> fresh;
  ASSERT_TRUE(wait_until(30s, [&] { return !(fresh = server.take_new_clients()).empty(); }));
  server.broadcast("before the welcome");  // not for it yet
  server.welcome(fresh.front(), {"w1", "w2"});
  server.broadcast("b1");
  server.broadcast("b2");
  EXPECT_EQ(client.read(), "w1");
  EXPECT_EQ(client.read(), "w2");
  EXPECT_EQ(client.read(), "b1");
  EXPECT_EQ(client.read(), "b2");
  EXPECT_EQ(server.stats().clients, 1u);
  EXPECT_EQ(server.stats().dropped, 0u);
  server.welcome(12345, {"to nobody"});  // an unknown client is ignored
}

// A client that never reads fills its socket buffers, then its queue: the broadcaster goes on
// (it would hang here if it waited on the client), the overflow is dropped and counted, and
// a client that reads still gets the newest messages.
TEST(WebServer, AClientThatNeverReadsNeverBlocksTheBroadcasterItsDropsAreCounted) {
  constexpr std::size_t kDepth = 64;
  WebServer server(loopback(kDepth), monitor_assets());
  Client stalled(server.port());
  welcome_next(server);
  Client reader(server.port());
  welcome_next(server);
  std::atomic<bool> got_end{false};
  std::thread reading([&] {
    while (auto m = reader.read(120s)) {
      if (*m == "end") {
        got_end = true;
        return;
      }
    }
  });

  constexpr int kMessages = 4000;  // 256 MB: far beyond any socket buffer
  std::atomic<bool> done{false};
  std::thread broadcaster([&] {
    const std::string payload(64 * 1024, 'x');
    for (int i = 0; i < kMessages; ++i) {
      server.broadcast(payload);
    }
    server.broadcast("end");
    done = true;
  });
  const bool finished = wait_until(60s, [&] { return done.load(); });
  ASSERT_TRUE(finished) << "the broadcaster waited on a client that does not read";
  broadcaster.join();
  ASSERT_TRUE(wait_until(120s, [&] { return got_end.load(); })) << "the reading client starved";
  reading.join();

  const WebServerStats st = server.stats();
  EXPECT_EQ(st.clients, 2u);
  // Two clients, kMessages + 1 each: each one is sent, dropped, queued or in flight.
  const std::uint64_t total = 2 * (kMessages + 1);
  EXPECT_GT(st.dropped, static_cast<std::uint64_t>(kMessages / 2)) << "the stalled client's";
  EXPECT_LE(st.sent + st.dropped, total);
  // The last write to the reader may be counted as sent just after the reader has it.
  EXPECT_TRUE(wait_until(60s,
                         [&] {
                           const WebServerStats now = server.stats();
                           return now.sent + now.dropped + kDepth + 1 >= total;
                         }))
      << "sent " << server.stats().sent << ", dropped " << server.stats().dropped;
}

// Any web site can make a browser open ws://127.0.0.1:PORT/ws, or reach this server under a
// name of its own that it rebinds to 127.0.0.1: neither may read the telemetry.
TEST(WebServer, APageOfAnotherSiteOrAnotherHostNameIsRefused) {
  WebServer server(loopback(), monitor_assets());
  const std::string here = "127.0.0.1:" + std::to_string(server.port());
  EXPECT_EQ(request(server.port(), http::verb::get, "/").status, 200u);
  EXPECT_EQ(request(server.port(), http::verb::get, "/",
                    {{"Host", "localhost:" + std::to_string(server.port())}})
                .status,
            200u);
  const Reply rebound = request(server.port(), http::verb::get, "/api/robots",
                                {{"Host", "attacker.example:" + std::to_string(server.port())}});
  EXPECT_EQ(rebound.status, 403u);
  EXPECT_NE(rebound.body.find("does not name this server"), std::string::npos) << rebound.body;

  // A browser's WebSocket handshake, as raw HTTP, so that a refusal's status and reason show.
  const auto handshake = [&](const std::string& origin) {
    return request(server.port(), http::verb::get, "/ws",
                   {{"Connection", "Upgrade"},
                    {"Upgrade", "websocket"},
                    {"Sec-WebSocket-Version", "13"},
                    {"Sec-WebSocket-Key", "dGhlIHNhbXBsZSBub25jZQ=="},
                    {"Origin", origin}});
  };
  const Reply own = handshake("http://" + here);
  EXPECT_EQ(own.status, 101u) << own.body;
  const Reply foreign = handshake("http://attacker.example");
  EXPECT_EQ(foreign.status, 403u);
  EXPECT_NE(foreign.body.find("a page of http://attacker.example may not read"), std::string::npos)
      << foreign.body;
  EXPECT_EQ(handshake("http://127.0.0.1:1").status, 403u) << "another port is another site";
  EXPECT_TRUE(wait_until(30s, [&] { return server.take_new_clients().size() == 1; }))
      << "only the page's own handshake became a client";
  EXPECT_TRUE(server.take_new_clients().empty());
}

TEST(WebServer, AClientThatAnswersNothingIsClosedOneThatReadsStays) {
  WebServer server(loopback(256, 500ms), monitor_assets());
  // Reads (and so answers the server's pings) on a thread of its own, counting the pings.
  Client live(server.port());
  welcome_next(server);
  std::atomic<int> pings{0};
  live.ws().control_callback([&](websocket::frame_type kind, beast::string_view) {
    if (kind == websocket::frame_type::ping) {
      ++pings;
    }
  });
  std::optional<std::string> got;
  std::thread reading([&] { got = live.read(120s); });

  {
    Client silent(server.port());  // connected, never reads: never answers a ping
    welcome_next(server);
    EXPECT_EQ(server.stats().clients, 2u);
    ASSERT_TRUE(wait_until(60s, [&] { return server.stats().closed == 1; }))
        << "a silent client was never closed";
    // The live one has been idle as long, and was pinged and kept.
    ASSERT_TRUE(wait_until(60s, [&] { return pings.load() >= 4; }));
    EXPECT_EQ(server.stats().clients, 1u);
    EXPECT_EQ(server.stats().closed, 1u);
  }
  server.broadcast("still there");
  reading.join();  // the read ends with that message
  EXPECT_EQ(got, "still there");
  EXPECT_TRUE(wait_until(30s, [&] { return server.stats().sent == 1; }));
}

TEST(WebServer, APortInUseOrAnAddressNotOfThisHostIsOneClearError) {
  WebServer first(loopback(), monitor_assets());
  WebServerConfig same = loopback();
  same.listen.port = first.port();
  try {
    WebServer second(same, monitor_assets());
    FAIL() << "two servers on one port";
  } catch (const WebError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot listen on 127.0.0.1:" + std::to_string(first.port()) +
                                         ": Address already in use");
  }
  WebServerConfig foreign = loopback();
  foreign.listen.address = "192.0.2.1";  // TEST-NET-1: no host has it
  try {
    WebServer server(foreign, monitor_assets());
    FAIL() << "bound an address that is not this host's";
  } catch (const WebError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot listen on 192.0.2.1:0: Cannot assign requested address");
  }
}

}  // namespace
}  // namespace ddmr::web
