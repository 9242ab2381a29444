#include "ddmr/web/listen_address.hpp"

#include <boost/asio/ip/address.hpp>
#include <charconv>
#include <stdexcept>

namespace ddmr::web {

ListenAddress parse_listen_address(std::string_view text) {
  std::string quoted(1, '\'');  // appended, not "'" + ...: GCC 12's -Wrestrict misfires on that
  quoted.append(text);
  quoted += '\'';
  ListenAddress out;
  std::string_view port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string_view::npos) {
    std::string_view addr = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (addr.size() >= 2 && addr.front() == '[' && addr.back() == ']') {
      addr = addr.substr(1, addr.size() - 2);
      boost::system::error_code ec;
      const auto a = boost::asio::ip::make_address(std::string(addr), ec);
      if (ec || !a.is_v6()) {
        throw std::invalid_argument("bad IPv6 address in " + quoted +
                                    " (expected e.g. [::1]:8080)");
      }
    } else {
      boost::system::error_code ec;
      const auto a = boost::asio::ip::make_address(std::string(addr), ec);
      if (ec || !a.is_v4()) {
        throw std::invalid_argument(
            "bad address in " + quoted +
            " (expected [ADDR:]PORT with a numeric IPv4 address, or [IPv6]:PORT)");
      }
    }
    out.address = std::string(addr);
  }
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc{} || end != port.data() + port.size() || value > 65535) {
    throw std::invalid_argument("bad port in " + quoted +
                                " (expected 0..65535; 0 picks a free one)");
  }
  out.port = static_cast<std::uint16_t>(value);
  return out;
}

}  // namespace ddmr::web
