#pragma once

// The messages of the Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1,
// foxglove/ws-protocol's docs/spec.md) that ddmr's read-only server sends and the client
// messages it reads. Text messages are JSON objects with an "op"; binary ones start with a
// one-byte opcode, integers little-endian. Pure functions, no I/O.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace ddmr::web {

inline constexpr std::string_view kFoxgloveSubprotocol = "foxglove.websocket.v1";

/// A channel as Advertise describes it.
struct FoxgloveChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;  ///< of the messages: "cdr"
  std::string schema_name;
  std::string schema_encoding;  ///< "omgidl", "ros2msg"
  std::string schema;
};

/// Server Info: capabilities ["time"] only (no client publishing, parameters or services).
[[nodiscard]] std::string server_info_message(std::string_view name, std::string_view session_id);
[[nodiscard]] std::string advertise_message(std::span<const FoxgloveChannel> channels);
[[nodiscard]] std::string unadvertise_message(std::span<const std::uint32_t> channel_ids);
/// Status: level 0 info, 1 warning, 2 error.
[[nodiscard]] std::string status_message(int level, std::string_view message);

/// Message Data: opcode 0x01, subscription id (uint32), log time (uint64 ns), payload.
[[nodiscard]] std::string message_data(std::uint32_t subscription_id, std::uint64_t log_time_ns,
                                       std::span<const std::uint8_t> payload);
/// Time: opcode 0x02, timestamp (uint64 ns).
[[nodiscard]] std::string time_message(std::uint64_t timestamp_ns);

/// What a client sent. Subscribe: (subscription id, channel id) pairs.
struct FoxgloveSubscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;
};
struct FoxgloveUnsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
/// A well-formed message this server does not serve (client advertise, parameters,
/// services, ...): `op` names it.
struct FoxgloveUnsupported {
  std::string op;
};
/// Not a message of the protocol: `why`.
struct FoxgloveMalformed {
  std::string why;
};
using FoxgloveClientMessage =
    std::variant<FoxgloveSubscribe, FoxgloveUnsubscribe, FoxgloveUnsupported, FoxgloveMalformed>;

/// A client's text message. Never throws: bad input is FoxgloveMalformed.
[[nodiscard]] FoxgloveClientMessage parse_client_message(std::string_view text);

}  // namespace ddmr::web
