#include "ddmr/web/same_origin.hpp"

#include <unistd.h>

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <cctype>
#include <charconv>

namespace ddmr::web {

namespace {

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

bool host_is_ours(std::string_view host, std::uint16_t port, std::span<const std::string> names) {
  std::string_view name = host;
  std::string_view port_text;
  bool literal = false;
  if (!host.empty() && host.front() == '[') {
    const auto close = host.find(']');
    if (close == std::string_view::npos) {
      return false;
    }
    boost::system::error_code ec;
    const auto a = boost::asio::ip::make_address(std::string(host.substr(1, close - 1)), ec);
    if (ec || !a.is_v6()) {
      return false;
    }
    literal = true;
    const std::string_view rest = host.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') {
        return false;
      }
      port_text = rest.substr(1);
    }
  } else {
    const auto colon = host.rfind(':');
    if (colon != std::string_view::npos) {
      name = host.substr(0, colon);
      port_text = host.substr(colon + 1);
    }
    boost::system::error_code ec;
    const auto a = boost::asio::ip::make_address(std::string(name), ec);
    literal = !ec && a.is_v4();
  }
  unsigned given = 80;
  if (!port_text.empty() || host.ends_with(':')) {
    const auto [end, ec] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), given);
    if (ec != std::errc{} || end != port_text.data() + port_text.size()) {
      return false;
    }
  }
  if (given != port) {
    return false;
  }
  if (literal || same_name(name, "localhost")) {
    return true;
  }
  return std::any_of(names.begin(), names.end(),
                     [&](const std::string& n) { return !n.empty() && same_name(name, n); });
}

bool origin_is_ours(std::string_view origin, std::string_view host) {
  if (origin.empty()) {
    return true;
  }
  constexpr std::string_view kScheme = "http://";
  return origin.size() == kScheme.size() + host.size() && origin.starts_with(kScheme) &&
         same_name(origin.substr(kScheme.size()), host);
}

std::vector<std::string> own_host_names() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') {
    return {};
  }
  const std::string name(buf);
  return {name, name + ".local"};
}

}  // namespace ddmr::web
