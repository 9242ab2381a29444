#pragma once

// Which requests come from this server's own page. A browser lets any web site open a
// WebSocket to ws://127.0.0.1:PORT/ and, by DNS rebinding (a name of the attacker's that
// resolves to 127.0.0.1 a second time round), fetch its pages, so binding 127.0.0.1 alone
// would let every site an operator visits read the fleet's telemetry. Two checks close both:
// the Host header must name this server in a way a rebinding cannot (an IP literal,
// "localhost", or this machine's own name), and a WebSocket handshake that carries an Origin
// (every browser's does) must come from the page of that same Host. Not real-time code.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ddmr::web {

/// True if `host` (the Host header: "name[:port]", "[v6][:port]") is an IPv4 or bracketed
/// IPv6 literal, "localhost", or one of `names` (compared without case), and its port is
/// `port` (no port: 80).
[[nodiscard]] bool host_is_ours(std::string_view host, std::uint16_t port,
                                std::span<const std::string> names);

/// True if a WebSocket handshake with this `origin` (empty: the header is absent, a client
/// that no web page can be) belongs to the page served at `host`: "http://" + host.
[[nodiscard]] bool origin_is_ours(std::string_view origin, std::string_view host);

/// This machine's names a browser may use for it: gethostname() and NAME.local (mDNS).
[[nodiscard]] std::vector<std::string> own_host_names();

}  // namespace ddmr::web
