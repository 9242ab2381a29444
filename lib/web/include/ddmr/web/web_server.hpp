#pragma once

// The web view's server (`ddmr monitor --web`): HTTP and WebSocket on one port with
// Boost.Beast, on an I/O thread of its own. It serves the page's files from memory (GET /,
// /monitor.js, ...), JSON documents the caller sets (GET /api/robots), and /ws, a WebSocket
// on which it sends what the caller broadcasts. It reads nothing from the page but the
// WebSocket's own control frames: the view is read-only.
//
// The caller (the monitor's DDS reading thread) never waits for a client: each client has
// a bounded queue (OutgoingQueue) that drops its oldest message when full, and counts it. A
// client that sends nothing at all, not even the answer to a ping, for `idle_timeout` (a
// closed laptop, a stopped browser) is closed. A new client receives nothing until the
// caller welcomes it (take_new_clients, welcome), so that it gets the state so far first.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ddmr/web/asset.hpp"
#include "ddmr/web/listen_address.hpp"
#include "ddmr/web/outgoing_queue.hpp"
#include "ddmr/web/web_server_stats.hpp"

namespace ddmr::web {

/// The server could not start (the address is not this host's, the port is taken, ...).
class WebError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WebServerConfig {
  ListenAddress listen;
  std::size_t queue_depth = 256;  ///< messages per client
  std::chrono::milliseconds idle_timeout{10'000};
};

class WebServer {
 public:
  /// Binds, listens and starts the I/O thread. Throws WebError.
  WebServer(const WebServerConfig& config, std::span<const Asset> assets);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// The bound port (the one the system picked for port 0).
  [[nodiscard]] std::uint16_t port() const noexcept;
  /// "http://ADDR:PORT/" (IPv6 in brackets).
  [[nodiscard]] std::string url() const;

  /// To every welcomed client. Any thread; waits on no client.
  void broadcast(std::string message);
  /// Clients connected since the last call, not yet receiving broadcasts.
  [[nodiscard]] std::vector<std::uint64_t> take_new_clients();
  /// Queues `messages` for a new client, then lets broadcasts reach it. An unknown (already
  /// gone) client is ignored.
  void welcome(std::uint64_t client, const std::vector<std::string>& messages);
  /// Serves `body` as application/json at GET `path` from now on.
  void set_json(const std::string& path, std::string body);

  [[nodiscard]] WebServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ddmr::web
