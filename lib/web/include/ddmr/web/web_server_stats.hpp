#pragma once

#include <cstddef>
#include <cstdint>

namespace ddmr::web {

/// What the web server has done since it started: the page shows it, tests read it.
struct WebServerStats {
  std::size_t clients = 0;    ///< WebSocket clients connected now
  std::uint64_t sent = 0;     ///< messages written to clients
  std::uint64_t dropped = 0;  ///< messages dropped because a client's queue was full
  std::uint64_t closed = 0;   ///< clients closed: gone, failed, or silent past the idle timeout
};

}  // namespace ddmr::web
