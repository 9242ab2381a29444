#pragma once

// A read-only Foxglove WebSocket server (`ddmr monitor --foxglove`, docs/foxglove.md): the
// subprotocol foxglove.websocket.v1 on its own port, with Boost.Beast on an I/O thread of
// its own. It knows channels, not robots: the caller advertises and unadvertises channels
// and publishes each message once; a client gets Server Info and every channel advertised
// when it connects, and the messages of the channels it subscribed to. It serves no client
// publishing, parameters or services: such a request is answered with an error status.
//
// The web view's rules: the Host check against DNS rebinding, and a WebSocket only from a
// client without an Origin (not a browser page), or the page of the same host, or one of
// `allowed_origins` (the Foxglove or Lichtblick web app's). The caller (the monitor's DDS
// reading thread) never waits for a client: each client's messages go to a bounded queue
// (FoxgloveQueue) that drops its oldest data message when full, and counts it; advertisements
// and statuses keep their place in the order and are never dropped (a client that lets 1024
// of them pile up is closed). A client that sends
// nothing, not even the answer to a ping, for `idle_timeout` is closed.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ddmr/web/foxglove_protocol.hpp"
#include "ddmr/web/listen_address.hpp"
#include "ddmr/web/web_server.hpp"
#include "ddmr/web/web_server_stats.hpp"

namespace ddmr::web {

struct FoxgloveServerConfig {
  ListenAddress listen;
  std::size_t queue_depth = 1024;  ///< data messages per client
  std::chrono::milliseconds idle_timeout{10'000};
  std::vector<std::string> allowed_origins;  ///< exact, "https://app.example"
  std::string name = "ddmr";                 ///< Server Info's name
};

class FoxgloveServer {
 public:
  /// Binds, listens and starts the I/O thread. Throws WebError.
  explicit FoxgloveServer(const FoxgloveServerConfig& config);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  [[nodiscard]] std::uint16_t port() const noexcept;
  /// "ws://ADDR:PORT" (IPv6 in brackets).
  [[nodiscard]] std::string url() const;

  /// Advertises the channels (their ids are ignored) to every client; returns their ids.
  /// Any thread.
  std::vector<std::uint32_t> advertise(std::vector<FoxgloveChannel> channels);
  /// Unadvertises them: clients are told, their subscriptions to them end.
  void unadvertise(std::span<const std::uint32_t> channel_ids);
  /// True if some client is subscribed to the channel (the caller may skip encoding).
  [[nodiscard]] bool subscribed(std::uint32_t channel_id) const;
  /// To every client subscribed to the channel, stamped log_time_ns. Waits on no client.
  void publish(std::uint32_t channel_id, std::uint64_t log_time_ns,
               std::span<const std::uint8_t> payload);
  /// Publishes, and keeps the message: a client that subscribes later gets it first.
  void publish_latched(std::uint32_t channel_id, std::uint64_t log_time_ns,
                       std::span<const std::uint8_t> payload);
  /// A Time message to every client.
  void broadcast_time(std::uint64_t time_ns);

  [[nodiscard]] WebServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ddmr::web
