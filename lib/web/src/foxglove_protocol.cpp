#include "ddmr/web/foxglove_protocol.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace ddmr::web {
namespace {

using nlohmann::json;

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i)
    out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

// A JSON number that is a uint32 (the protocol's ids), else false.
bool as_u32(const json& j, std::uint32_t& out) {
  if (!j.is_number_integer() && !j.is_number_unsigned())
    return false;
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v > std::numeric_limits<std::uint32_t>::max())
      return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  const auto v = j.get<std::int64_t>();
  if (v < 0 || v > std::numeric_limits<std::uint32_t>::max())
    return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

FoxgloveClientMessage parse_subscribe(const json& m) {
  const auto it = m.find("subscriptions");
  if (it == m.end() || !it->is_array())
    return FoxgloveMalformed{"subscribe: no subscriptions array"};
  FoxgloveSubscribe s;
  for (const json& e : *it) {
    std::uint32_t id = 0;
    std::uint32_t channel = 0;
    if (!e.is_object() || !e.contains("id") || !e.contains("channelId") || !as_u32(e["id"], id) ||
        !as_u32(e["channelId"], channel))
      return FoxgloveMalformed{"subscribe: each subscription needs an id and a channelId (uint32)"};
    s.subscriptions.emplace_back(id, channel);
  }
  return s;
}

FoxgloveClientMessage parse_unsubscribe(const json& m) {
  const auto it = m.find("subscriptionIds");
  if (it == m.end() || !it->is_array())
    return FoxgloveMalformed{"unsubscribe: no subscriptionIds array"};
  FoxgloveUnsubscribe u;
  for (const json& e : *it) {
    std::uint32_t id = 0;
    if (!as_u32(e, id))
      return FoxgloveMalformed{"unsubscribe: a subscription id is not a uint32"};
    u.subscription_ids.push_back(id);
  }
  return u;
}

}  // namespace

std::string server_info_message(std::string_view name, std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array({"time"})},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_message(std::span<const FoxgloveChannel> channels) {
  json list = json::array();
  for (const FoxgloveChannel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schemaEncoding", c.schema_encoding},
                    {"schema", c.schema}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise_message(std::span<const std::uint32_t> channel_ids) {
  return json{{"op", "unadvertise"},
              {"channelIds", std::vector<std::uint32_t>(channel_ids.begin(), channel_ids.end())}}
      .dump();
}

std::string status_message(int level, std::string_view message) {
  // Replacement of invalid UTF-8: the message may quote what a client sent.
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t log_time_ns,
                         std::span<const std::uint8_t> payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back('\x01');
  put_le(out, subscription_id, 4);
  put_le(out, log_time_ns, 8);
  out.append(reinterpret_cast<const char*>(payload.data()), payload.size());
  return out;
}

std::string time_message(std::uint64_t timestamp_ns) {
  std::string out(1, '\x02');
  put_le(out, timestamp_ns, 8);
  return out;
}

FoxgloveClientMessage parse_client_message(std::string_view text) {
  const json m = json::parse(text, nullptr, false);
  if (m.is_discarded() || !m.is_object())
    return FoxgloveMalformed{"not a JSON object"};
  const auto op = m.find("op");
  if (op == m.end() || !op->is_string())
    return FoxgloveMalformed{"no \"op\""};
  const auto& name = op->get_ref<const std::string&>();
  if (name == "subscribe")
    return parse_subscribe(m);
  if (name == "unsubscribe")
    return parse_unsubscribe(m);
  return FoxgloveUnsupported{name};
}

}  // namespace ddmr::web
