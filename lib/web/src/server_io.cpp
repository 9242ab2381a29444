#include "ddmr/web/server_io.hpp"

#include <cstdio>
#include <exception>
#include <string>

#include "ddmr/web/web_server.hpp"

namespace ddmr::web {

std::uint16_t listen_on(boost::asio::ip::tcp::acceptor& acceptor, const ListenAddress& listen) {
  namespace net = boost::asio;
  const std::string& a = listen.address;
  const std::string where =
      (a.find(':') != std::string::npos ? "[" + a + "]" : a) + ":" + std::to_string(listen.port);
  boost::system::error_code ec;
  const auto address = net::ip::make_address(a, ec);
  if (ec) {
    throw WebError("bad address " + a);
  }
  const net::ip::tcp::endpoint endpoint(address, listen.port);
  if (acceptor.open(endpoint.protocol(), ec); ec) {
    throw WebError("cannot open a socket for " + where + ": " + ec.message());
  }
  acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (acceptor.bind(endpoint, ec); ec) {
    throw WebError("cannot listen on " + where + ": " + ec.message());
  }
  if (acceptor.listen(net::socket_base::max_listen_connections, ec); ec) {
    throw WebError("cannot listen on " + where + ": " + ec.message());
  }
  return acceptor.local_endpoint().port();
}

std::thread start_io_thread(boost::asio::io_context& ioc, const char* name) {
  return std::thread([&ioc, name] {
    for (;;) {
      try {
        ioc.run();
        return;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "ddmr monitor: %s: %s\n", name, e.what());
      }
    }
  });
}

}  // namespace ddmr::web
