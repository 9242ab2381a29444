#pragma once

// What the web view's server and the Foxglove server share where they meet the network: the
// listening socket, and the one thread every handler of a server runs on. Neither is real-time
// safe (the monitor has no real-time thread).

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <cstdint>
#include <thread>

#include "ddmr/web/listen_address.hpp"

namespace ddmr::web {

/// Opens, binds (SO_REUSEADDR) and listens `acceptor` on `listen`; returns the port it got
/// (port 0: the system's pick). Throws WebError naming the address ("cannot listen on
/// 127.0.0.1:8080: Address already in use").
std::uint16_t listen_on(boost::asio::ip::tcp::acceptor& acceptor, const ListenAddress& listen);

/// Runs `ioc` on a new thread until it is stopped. An exception out of a handler is one
/// client's trouble, not the server's: printed ("ddmr monitor: NAME: what") and the loop goes on.
std::thread start_io_thread(boost::asio::io_context& ioc, const char* name);

}  // namespace ddmr::web
