#include "ddmr/web/foxglove_server.hpp"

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
#include <type_traits>

#include "ddmr/web/foxglove_queue.hpp"
#include "ddmr/web/same_origin.hpp"
#include "ddmr/web/server_io.hpp"

namespace ddmr::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
class FoxSession;
constexpr std::size_t kMaxControlMessages = 1024;
struct Latched {
  std::uint64_t log_time_ns = 0;
  std::vector<std::uint8_t> payload;
};
}  // namespace

struct FoxgloveServer::Impl {
  net::io_context ioc{1};  // first: destroyed last
  tcp::acceptor acceptor{ioc};
  net::steady_timer accept_retry{ioc};
  FoxgloveServerConfig config;
  std::vector<std::string> host_names;
  std::uint16_t port = 0;
  std::string session_id;

  mutable std::mutex mutex;  // below, and every session's subscriptions and control queue
  std::map<std::uint64_t, std::shared_ptr<FoxSession>> sessions;
  std::map<std::uint32_t, FoxgloveChannel> channels;
  std::map<std::uint32_t, Latched> latched;
  std::uint32_t next_channel = 1;
  std::uint64_t next_session = 1;
  std::uint64_t dropped_by_closed = 0;
  std::uint64_t closed = 0;
  std::atomic<std::uint64_t> sent{0};
  std::thread thread;

  void do_accept();
  void remove(std::uint64_t id, const FoxgloveQueue& queue);
};

namespace {

class FoxSession : public std::enable_shared_from_this<FoxSession> {
 public:
  FoxSession(tcp::socket&& socket, FoxgloveServer::Impl& server)
      : ws_(std::move(socket)),
        server_(server),
        queue_(server.config.queue_depth, kMaxControlMessages) {}

  void start(const http::request<http::string_body>& req) {
    ws_.set_option(websocket::stream_base::timeout{std::chrono::seconds(10),
                                                   server_.config.idle_timeout, true});
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::server, "ddmr");
      res.set(http::field::sec_websocket_protocol, std::string(kFoxgloveSubprotocol));
    }));
    ws_.read_message_max(64 * 1024);
    ws_.async_accept(req, beast::bind_front_handler(&FoxSession::on_accept, shared_from_this()));
  }

  // The members below with "locked": the caller holds server_.mutex.
  void control_locked(std::string m) {
    if (!queue_.push_control(std::make_shared<const std::string>(std::move(m)))) {
      net::post(ws_.get_executor(), [self = shared_from_this()] { self->fail(); });
      return;
    }
    kick();
  }
  void data(std::string m) {
    queue_.push_data(std::make_shared<const std::string>(std::move(m)));
    kick();
  }
  [[nodiscard]] std::optional<std::uint32_t> subscription_locked(std::uint32_t channel) const {
    const auto it = by_channel_.find(channel);
    return it == by_channel_.end() ? std::nullopt : std::optional(it->second);
  }
  void drop_channel_locked(std::uint32_t channel) {
    if (const auto it = by_channel_.find(channel); it != by_channel_.end()) {
      subscriptions_.erase(it->second);
      by_channel_.erase(it);
    }
  }
  [[nodiscard]] std::uint64_t dropped() const { return queue_.dropped(); }

 private:
  void kick() {
    if (!writing_.exchange(true))
      net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
  }

  void on_accept(beast::error_code ec) {
    if (ec)
      return;
    {
      std::lock_guard lock(server_.mutex);
      id_ = server_.next_session++;
      server_.sessions.emplace(id_, shared_from_this());
      control_locked(server_info_message(server_.config.name, server_.session_id));
      std::vector<FoxgloveChannel> all;
      for (const auto& [cid, c] : server_.channels)
        all.push_back(c);
      control_locked(advertise_message(all));
    }
    do_read();
  }

  void do_read() {
    ws_.async_read(in_, beast::bind_front_handler(&FoxSession::on_read, shared_from_this()));
  }
  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      fail();
      return;
    }
    const std::string text = beast::buffers_to_string(in_.data());
    in_.clear();
    std::lock_guard lock(server_.mutex);
    if (!ws_.got_text())
      control_locked(status_message(2,
                                    "binary client messages (client publishing, service "
                                    "calls) are not served: this server is read-only"));
    else
      handle_locked(parse_client_message(text));
    do_read();
  }

  void handle_locked(const FoxgloveClientMessage& message) {
    if (const auto* s = std::get_if<FoxgloveSubscribe>(&message)) {
      for (const auto& [sub, channel] : s->subscriptions)
        subscribe_locked(sub, channel);
    } else if (const auto* u = std::get_if<FoxgloveUnsubscribe>(&message)) {
      for (const std::uint32_t sub : u->subscription_ids) {
        const auto it = subscriptions_.find(sub);
        if (it == subscriptions_.end()) {
          control_locked(status_message(1, "unsubscribe: no subscription " + std::to_string(sub)));
          continue;
        }
        by_channel_.erase(it->second);
        subscriptions_.erase(it);
      }
    } else if (const auto* n = std::get_if<FoxgloveUnsupported>(&message)) {
      control_locked(status_message(2, "\"" + n->op +
                                           "\" is not served: this server is read-only "
                                           "(no client publishing, parameters or services)"));
    } else {
      control_locked(
          status_message(2, "not understood: " + std::get<FoxgloveMalformed>(message).why));
    }
  }

  void subscribe_locked(std::uint32_t sub, std::uint32_t channel) {
    const std::string what = "subscribe: ";
    if (server_.channels.count(channel) == 0) {
      control_locked(status_message(2, what + "no channel " + std::to_string(channel)));
    } else if (subscriptions_.count(sub) > 0) {
      control_locked(
          status_message(2, what + "subscription id " + std::to_string(sub) + " is in use"));
    } else if (by_channel_.count(channel) > 0) {
      control_locked(
          status_message(2, what + "already subscribed to channel " + std::to_string(channel)));
    } else {
      subscriptions_.emplace(sub, channel);
      by_channel_.emplace(channel, sub);
      if (const auto l = server_.latched.find(channel); l != server_.latched.end())
        data(message_data(sub, l->second.log_time_ns, l->second.payload));
    }
  }

  // I/O thread. writing_ is true while a write is in flight or scheduled.
  void write_next() {
    if (failed_)
      return;
    for (;;) {
      if (auto frame = queue_.pop()) {
        current_ = std::move(frame->bytes);
        ws_.text(frame->text);
        ws_.async_write(net::buffer(*current_),
                        beast::bind_front_handler(&FoxSession::on_write, shared_from_this()));
        return;
      }
      writing_.store(false);
      // A push between pop() and the store saw writing_ true and scheduled nothing.
      if (queue_.size() == 0 || writing_.exchange(true))
        return;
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
    if (failed_)
      return;
    failed_ = true;
    beast::get_lowest_layer(ws_).close();
    if (id_ != 0)
      server_.remove(id_, queue_);
  }

  websocket::stream<beast::tcp_stream> ws_;
  FoxgloveServer::Impl& server_;
  FoxgloveQueue queue_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // locked: id -> channel
  std::map<std::uint32_t, std::uint32_t> by_channel_;     // locked: channel -> id
  std::atomic<bool> writing_{false};
  bool failed_ = false;  // I/O thread only
  std::uint64_t id_ = 0;
  SharedMessage current_;
  beast::flat_buffer in_;
};

// True if the handshake offers the subprotocol (Sec-WebSocket-Protocol: a, b, ...).
bool offers_subprotocol(std::string_view offered) {
  while (!offered.empty()) {
    const auto comma = offered.find(',');
    std::string_view one = offered.substr(0, comma);
    while (!one.empty() && one.front() == ' ')
      one.remove_prefix(1);
    while (!one.empty() && one.back() == ' ')
      one.remove_suffix(1);
    if (one == kFoxgloveSubprotocol)
      return true;
    offered = comma == std::string_view::npos ? "" : offered.substr(comma + 1);
  }
  return false;
}

http::response<http::string_body> plain(const http::request<http::string_body>& req,
                                        http::status status, std::string body) {
  http::response<http::string_body> res;
  res.version(req.version());
  res.keep_alive(false);
  res.result(status);
  res.set(http::field::server, "ddmr");
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

bool origin_allowed(std::string_view origin, std::string_view host,
                    const std::vector<std::string>& allowed) {
  if (origin_is_ours(origin, host))
    return true;
  for (const std::string& a : allowed) {
    if (origin == a)
      return true;
  }
  return false;
}

// One HTTP request: the WebSocket handshake, or a refusal that says why.
class FoxHttpSession : public std::enable_shared_from_this<FoxHttpSession> {
 public:
  FoxHttpSession(tcp::socket&& socket, FoxgloveServer::Impl& server)
      : stream_(std::move(socket)), server_(server) {}

  void run() {
    parser_.body_limit(16 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, parser_,
                     beast::bind_front_handler(&FoxHttpSession::on_read, shared_from_this()));
  }

 private:
  void on_read(beast::error_code ec, std::size_t) {
    if (ec)
      return;
    const auto& req = parser_.get();
    const auto field = [&](http::field f) {
      return std::string_view(req[f].data(), req[f].size());
    };
    const std::string_view host = field(http::field::host);
    const std::string_view origin = field(http::field::origin);
    if (!host_is_ours(host, server_.port, server_.host_names)) {
      res_.emplace(plain(req, http::status::forbidden,
                         "Host '" + std::string(host) +
                             "' does not name this server: use its address, localhost or its "
                             "own name (docs/foxglove.md)\n"));
    } else if (!websocket::is_upgrade(req)) {
      res_.emplace(plain(req, http::status::upgrade_required,
                         "a Foxglove WebSocket server (foxglove.websocket.v1): open "
                         "ws://" +
                             std::string(host) + " in Foxglove or Lichtblick\n"));
    } else if (!offers_subprotocol(field(http::field::sec_websocket_protocol))) {
      res_.emplace(plain(req, http::status::bad_request,
                         "this server speaks the subprotocol foxglove.websocket.v1 only\n"));
    } else if (!origin_allowed(origin, host, server_.config.allowed_origins)) {
      res_.emplace(plain(req, http::status::forbidden,
                         "a page of " + std::string(origin) +
                             " may not read this server's telemetry (--foxglove-origin)\n"));
    } else {
      stream_.expires_never();
      std::make_shared<FoxSession>(stream_.release_socket(), server_)->start(req);
      return;
    }
    http::async_write(stream_, *res_, [self = shared_from_this()](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  FoxgloveServer::Impl& server_;
  beast::flat_buffer buffer_;
  http::request_parser<http::string_body> parser_;
  std::optional<http::response<http::string_body>> res_;
};

}  // namespace

void FoxgloveServer::Impl::remove(std::uint64_t id, const FoxgloveQueue& queue) {
  std::lock_guard lock(mutex);
  if (sessions.erase(id) > 0) {
    dropped_by_closed += queue.dropped();
    ++closed;
  }
}

void FoxgloveServer::Impl::do_accept() {
  acceptor.async_accept(ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted)
      return;
    if (ec) {  // out of descriptors or the like: try again shortly rather than spin
      accept_retry.expires_after(std::chrono::milliseconds(100));
      accept_retry.async_wait([this](beast::error_code wait_ec) {
        if (!wait_ec)
          do_accept();
      });
      return;
    }
    std::make_shared<FoxHttpSession>(std::move(socket), *this)->run();
    do_accept();
  });
}

FoxgloveServer::FoxgloveServer(const FoxgloveServerConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.config = config;
  s.host_names = own_host_names();
  s.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch() /
                                std::chrono::milliseconds(1));
  s.port = listen_on(s.acceptor, config.listen);
  s.do_accept();
  s.thread = start_io_thread(s.ioc, "foxglove server");
}

FoxgloveServer::~FoxgloveServer() {
  impl_->ioc.stop();
  impl_->thread.join();
  std::lock_guard lock(impl_->mutex);
  impl_->sessions.clear();
}

std::uint16_t FoxgloveServer::port() const noexcept {
  return impl_->port;
}

std::string FoxgloveServer::url() const {
  const std::string& a = impl_->config.listen.address;
  return "ws://" + (a.find(':') != std::string::npos ? "[" + a + "]" : a) + ":" +
         std::to_string(impl_->port);
}

std::vector<std::uint32_t> FoxgloveServer::advertise(std::vector<FoxgloveChannel> channels) {
  std::lock_guard lock(impl_->mutex);
  std::vector<std::uint32_t> ids;
  for (FoxgloveChannel& c : channels) {
    c.id = impl_->next_channel++;
    ids.push_back(c.id);
    impl_->channels.emplace(c.id, c);
  }
  const std::string m = advertise_message(channels);
  for (auto& [id, session] : impl_->sessions)
    session->control_locked(m);
  return ids;
}

void FoxgloveServer::unadvertise(std::span<const std::uint32_t> channel_ids) {
  std::lock_guard lock(impl_->mutex);
  for (const std::uint32_t c : channel_ids) {
    impl_->channels.erase(c);
    impl_->latched.erase(c);
  }
  const std::string m = unadvertise_message(channel_ids);
  for (auto& [id, session] : impl_->sessions) {
    for (const std::uint32_t c : channel_ids)
      session->drop_channel_locked(c);
    session->control_locked(m);
  }
}

bool FoxgloveServer::subscribed(std::uint32_t channel_id) const {
  std::lock_guard lock(impl_->mutex);
  for (const auto& [id, session] : impl_->sessions) {
    if (session->subscription_locked(channel_id))
      return true;
  }
  return false;
}

void FoxgloveServer::publish(std::uint32_t channel_id, std::uint64_t log_time_ns,
                             std::span<const std::uint8_t> payload) {
  std::lock_guard lock(impl_->mutex);
  for (auto& [id, session] : impl_->sessions) {
    if (const auto sub = session->subscription_locked(channel_id))
      session->data(message_data(*sub, log_time_ns, payload));
  }
}

void FoxgloveServer::publish_latched(std::uint32_t channel_id, std::uint64_t log_time_ns,
                                     std::span<const std::uint8_t> payload) {
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->channels.count(channel_id) == 0)
      return;
    impl_->latched[channel_id] = Latched{log_time_ns, {payload.begin(), payload.end()}};
  }
  publish(channel_id, log_time_ns, payload);
}

void FoxgloveServer::broadcast_time(std::uint64_t time_ns) {
  const std::string m = time_message(time_ns);
  std::lock_guard lock(impl_->mutex);
  for (auto& [id, session] : impl_->sessions)
    session->data(m);
}

WebServerStats FoxgloveServer::stats() const {
  std::lock_guard lock(impl_->mutex);
  WebServerStats st;
  st.clients = impl_->sessions.size();
  st.sent = impl_->sent.load(std::memory_order_relaxed);
  st.dropped = impl_->dropped_by_closed;
  for (const auto& [id, session] : impl_->sessions)
    st.dropped += session->dropped();
  st.closed = impl_->closed;
  return st;
}

}  // namespace ddmr::web
