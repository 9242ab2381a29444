#include "ddmr/scenario/discovery_server.hpp"

#include <cctype>

namespace ddmr::scenario {
namespace {

// Digits only, at most `max_digits`, value at most `max`.
bool parse_number(const std::string& s, std::size_t max_digits, unsigned long max,
                  unsigned long& out) {
  if (s.empty() || s.size() > max_digits) {
    return false;
  }
  out = 0;
  for (const char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) {
      return false;
    }
    out = out * 10 + static_cast<unsigned long>(c - '0');
  }
  return out <= max;
}

}  // namespace

std::optional<DiscoveryServerAddress> parse_discovery_server(const std::string& text,
                                                             std::string& why) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    why = "'" + text + "': expected IPV4:PORT (e.g. 127.0.0.1:11811)";
    return std::nullopt;
  }
  DiscoveryServerAddress a;
  const std::string host = text.substr(0, colon);
  std::size_t start = 0;
  for (int i = 0; i < 4; ++i) {
    const auto dot = i < 3 ? host.find('.', start) : host.size();
    unsigned long octet = 0;
    if (dot == std::string::npos || !parse_number(host.substr(start, dot - start), 3, 255, octet)) {
      why = "'" + text + "': the host must be a dotted IPv4 address (e.g. 127.0.0.1:11811)";
      return std::nullopt;
    }
    a.ipv4[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(octet);
    start = dot + 1;
  }
  if (start != host.size() + 1) {
    why = "'" + text + "': the host must be a dotted IPv4 address (e.g. 127.0.0.1:11811)";
    return std::nullopt;
  }
  if (a.ipv4 == std::array<std::uint8_t, 4>{0, 0, 0, 0}) {
    why = "'" + text + "': 0.0.0.0 is where a server listens, not an address to reach it at";
    return std::nullopt;
  }
  unsigned long port = 0;
  if (!parse_number(text.substr(colon + 1), 5, 65535, port) || port == 0) {
    why = "'" + text + "': the port must be 1..65535";
    return std::nullopt;
  }
  a.port = static_cast<std::uint16_t>(port);
  return a;
}

}  // namespace ddmr::scenario
