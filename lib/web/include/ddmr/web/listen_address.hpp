#pragma once

// The `[ADDR:]PORT` of `ddmr monitor --web`: PORT alone binds 127.0.0.1 (this host only);
// ADDR is an IPv4 address, or an IPv6 one in brackets ("[::]:8080"). Port 0 asks the system
// for a free port (the server reports the one it got).

#include <cstdint>
#include <string>
#include <string_view>

namespace ddmr::web {

struct ListenAddress {
  std::string address = "127.0.0.1";  ///< numeric, without brackets
  std::uint16_t port = 0;
};

/// Throws std::invalid_argument naming what is wrong ("bad port 'x' in '...': ...").
[[nodiscard]] ListenAddress parse_listen_address(std::string_view text);

}  // namespace ddmr::web
