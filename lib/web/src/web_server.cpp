#include "ddmr/web/web_server.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "ddmr/web/same_origin.hpp"
#include "ddmr/web/server_io.hpp"

namespace ddmr::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
class WsSession;
}  // namespace

struct WebServer::Impl {
  // Declared first, destroyed last: the sockets and pending handlers below belong to it.
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer accept_retry{ioc};
  WebServerConfig config;
  std::vector<std::string> host_names;  // this machine's, for the Host check (same_origin.hpp)
  std::span<const Asset> assets;
  std::uint16_t port = 0;

  mutable std::mutex mutex;  // the members below; held briefly, never across I/O
  std::map<std::uint64_t, std::shared_ptr<WsSession>> sessions;
  std::vector<std::uint64_t> fresh;  // connected, not yet welcomed
  std::map<std::string, std::string, std::less<>> json_docs;
  std::uint64_t next_id = 1;
  std::uint64_t dropped_by_closed = 0;
  std::uint64_t closed = 0;
  std::atomic<std::uint64_t> sent{0};

  std::thread thread;

  void do_accept();
  http::response<http::string_body> respond(const http::request<http::string_body>& req) const;
  http::response<http::string_body> forbidden(const http::request<http::string_body>& req,
                                              std::string why) const;
  std::uint64_t add(std::shared_ptr<WsSession> s);
  void remove(std::uint64_t id, const OutgoingQueue& queue);
};

namespace {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, WebServer::Impl& server)
      : ws_(std::move(socket)), server_(server), queue_(server.config.queue_depth) {}

  void start(const http::request<http::string_body>& req) {
    ws_.set_option(websocket::stream_base::timeout{std::chrono::seconds(10),
                                                   server_.config.idle_timeout, true});
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "ddmr"); }));
    ws_.text(true);
    ws_.read_message_max(4096);  // the page sends nothing; a client's message is discarded
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
  }

  /// Any thread.
  void enqueue(SharedMessage m) {
    queue_.push(std::move(m));
    if (!writing_.exchange(true)) {
      net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
    }
  }
  void activate() noexcept { active_.store(true); }
  [[nodiscard]] bool active() const noexcept { return active_.load(); }
  [[nodiscard]] std::uint64_t dropped() const { return queue_.dropped(); }
  [[nodiscard]] const OutgoingQueue& queue() const { return queue_; }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) {
      return;  // not a WebSocket after all, or the handshake timed out
    }
    id_ = server_.add(shared_from_this());
    do_read();
  }

  // The page sends nothing; reading keeps the idle timer and the ping/pong going and sees
  // the close. Whatever a client sends is discarded.
  void do_read() {
    ws_.async_read(in_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
  }
  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      fail();
      return;
    }
    in_.clear();
    do_read();
  }

  // I/O thread. writing_ is true while a write is in flight or scheduled.
  void write_next() {
    if (failed_) {
      return;
    }
    for (;;) {
      if ((current_ = queue_.pop())) {
        ws_.async_write(net::buffer(*current_),
                        beast::bind_front_handler(&WsSession::on_write, shared_from_this()));
        return;
      }
      writing_.store(false);
      // A push between pop() and the store saw writing_ true and scheduled nothing.
      if (queue_.size() == 0 || writing_.exchange(true)) {
        return;
      }
    }
  }
  void on_write(beast::error_code ec, std::size_t) {
    current_.reset();
    if (ec) {
      fail();
      return;
    }
    server_.sent.fetch_add(1, std::memory_order_relaxed);
    write_next();
  }

  void fail() {
    if (failed_) {
      return;
    }
    failed_ = true;
    beast::get_lowest_layer(ws_).close();  // the other pending operation ends too
    if (id_ != 0) {
      server_.remove(id_, queue_);
    }
  }

  websocket::stream<beast::tcp_stream> ws_;
  WebServer::Impl& server_;
  OutgoingQueue queue_;
  std::atomic<bool> writing_{false};
  std::atomic<bool> active_{false};
  bool failed_ = false;  // I/O thread only
  std::uint64_t id_ = 0;
  SharedMessage current_;
  beast::flat_buffer in_;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, WebServer::Impl& server)
      : stream_(std::move(socket)), server_(server) {}

  void run() { do_read(); }

 private:
  void do_read() {
    parser_.emplace();
    parser_->body_limit(16 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    const auto& req = parser_->get();
    const std::string_view host(req[http::field::host].data(), req[http::field::host].size());
    const std::string_view origin(req[http::field::origin].data(), req[http::field::origin].size());
    if (!host_is_ours(host, server_.port, server_.host_names)) {
      res_.emplace(server_.forbidden(
          req, "Host '" + std::string(host) +
                   "' does not name this server: use its address, localhost or its own "
                   "name (docs/telemetry.md, \"The web view\")\n"));
    } else if (websocket::is_upgrade(req) && req.target() == "/ws") {
      if (!origin_is_ours(origin, host)) {
        res_.emplace(server_.forbidden(
            req, "a page of " + std::string(origin) + " may not read this server's telemetry\n"));
      } else {
        stream_.expires_never();
        std::make_shared<WsSession>(stream_.release_socket(), server_)->start(req);
        return;
      }
    } else {
      res_.emplace(server_.respond(req));
    }
    http::async_write(stream_, *res_,
                      beast::bind_front_handler(&HttpSession::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    const bool close = !res_ || res_->need_eof();
    res_.reset();
    if (ec || close) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    do_read();
  }

  beast::tcp_stream stream_;
  WebServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::string_body>> res_;
};

}  // namespace

std::uint64_t WebServer::Impl::add(std::shared_ptr<WsSession> s) {
  std::lock_guard lock(mutex);
  const std::uint64_t id = next_id++;
  sessions.emplace(id, std::move(s));
  fresh.push_back(id);
  return id;
}

void WebServer::Impl::remove(std::uint64_t id, const OutgoingQueue& queue) {
  std::lock_guard lock(mutex);
  if (sessions.erase(id) > 0) {
    // Read under the lock, after the erase: no broadcast can reach this queue any more, so
    // no drop is lost between the count and the removal.
    dropped_by_closed += queue.dropped();
    ++closed;
  }
}

void WebServer::Impl::do_accept() {
  acceptor.async_accept(ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) {
      return;
    }
    if (ec) {
      // Out of descriptors (EMFILE) or the like: try again shortly rather than spin.
      accept_retry.expires_after(std::chrono::milliseconds(100));
      accept_retry.async_wait([this](beast::error_code wait_ec) {
        if (!wait_ec) {
          do_accept();
        }
      });
      return;
    }
    std::make_shared<HttpSession>(std::move(socket), *this)->run();
    do_accept();
  });
}

http::response<http::string_body> WebServer::Impl::forbidden(
    const http::request<http::string_body>& req, std::string why) const {
  http::response<http::string_body> res;
  res.version(req.version());
  res.keep_alive(false);
  res.result(http::status::forbidden);
  res.set(http::field::server, "ddmr");
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.body() = std::move(why);
  res.prepare_payload();
  return res;
}

http::response<http::string_body> WebServer::Impl::respond(
    const http::request<http::string_body>& req) const {
  http::response<http::string_body> res;
  res.version(req.version());
  res.keep_alive(req.keep_alive());
  res.set(http::field::server, "ddmr");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  const auto text = [&](http::status status, std::string body) {
    res.result(status);
    res.set(http::field::content_type, "text/plain; charset=utf-8");
    res.body() = std::move(body);
  };
  std::string_view target(req.target().data(), req.target().size());
  target = target.substr(0, target.find('?'));
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    text(http::status::method_not_allowed, "read-only: GET and HEAD only\n");
    res.set(http::field::allow, "GET, HEAD");
  } else if (target == "/ws") {
    text(http::status::upgrade_required, "/ws is a WebSocket\n");
    res.set(http::field::upgrade, "websocket");
  } else {
    const Asset* asset = nullptr;
    for (const Asset& a : assets) {
      if (a.path == target) {
        asset = &a;
      }
    }
    if (asset != nullptr) {
      res.result(http::status::ok);
      res.set(http::field::content_type, std::string(asset->content_type));
      res.set("Content-Security-Policy",
              "default-src 'self'; connect-src 'self' ws: wss:; img-src 'self' data:");
      res.body() = std::string(asset->body);
    } else {
      std::lock_guard lock(mutex);
      const auto doc = json_docs.find(target);
      if (doc != json_docs.end()) {
        res.result(http::status::ok);
        res.set(http::field::content_type, "application/json");
        res.body() = doc->second;
      } else {
        text(http::status::not_found, "not found\n");
      }
    }
  }
  res.prepare_payload();
  if (req.method() == http::verb::head) {
    const auto length = res.body().size();
    res.body().clear();
    res.content_length(length);
  }
  return res;
}

WebServer::WebServer(const WebServerConfig& config, std::span<const Asset> assets)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.config = config;
  s.assets = assets;
  s.host_names = own_host_names();
  s.port = listen_on(s.acceptor, config.listen);
  s.do_accept();
  s.thread = start_io_thread(s.ioc, "web server");
}

WebServer::~WebServer() {
  impl_->ioc.stop();
  impl_->thread.join();
  std::lock_guard lock(impl_->mutex);
  impl_->sessions.clear();  // the pending handlers, and their sessions, go with ioc
}

std::uint16_t WebServer::port() const noexcept {
  return impl_->port;
}

std::string WebServer::url() const {
  const std::string& a = impl_->config.listen.address;
  return "http://" + (a.find(':') != std::string::npos ? "[" + a + "]" : a) + ":" +
         std::to_string(impl_->port) + "/";
}

void WebServer::broadcast(std::string message) {
  const auto shared = std::make_shared<const std::string>(std::move(message));
  std::lock_guard lock(impl_->mutex);
  for (auto& [id, session] : impl_->sessions) {
    if (session->active()) {
      session->enqueue(shared);
    }
  }
}

std::vector<std::uint64_t> WebServer::take_new_clients() {
  std::lock_guard lock(impl_->mutex);
  return std::exchange(impl_->fresh, {});
}

void WebServer::welcome(std::uint64_t client, const std::vector<std::string>& messages) {
  std::lock_guard lock(impl_->mutex);
  const auto it = impl_->sessions.find(client);
  if (it == impl_->sessions.end()) {
    return;
  }
  for (const std::string& m : messages) {
    it->second->enqueue(std::make_shared<const std::string>(m));
  }
  it->second->activate();
}

void WebServer::set_json(const std::string& path, std::string body) {
  std::lock_guard lock(impl_->mutex);
  impl_->json_docs[path] = std::move(body);
}

WebServerStats WebServer::stats() const {
  std::lock_guard lock(impl_->mutex);
  WebServerStats st;
  st.clients = impl_->sessions.size();
  st.sent = impl_->sent.load(std::memory_order_relaxed);
  st.dropped = impl_->dropped_by_closed;
  for (const auto& [id, session] : impl_->sessions) {
    st.dropped += session->dropped();
  }
  st.closed = impl_->closed;
  return st;
}

}  // namespace ddmr::web
