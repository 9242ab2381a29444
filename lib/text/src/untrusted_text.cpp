#include "ddmr/text/untrusted_text.hpp"

#include <algorithm>

namespace ddmr::text {
namespace {

constexpr char kHex[] = "0123456789abcdef";
constexpr std::string_view kCut = "...";

// The escape of one byte into `e` (at most 4 characters); returns its length. `quotes`:
// '"' is escaped too.
std::size_t escape_byte(unsigned char u, char* e, bool quotes = true) noexcept {
  if (u == '\\' || (quotes && u == '"')) {
    e[0] = '\\';
    e[1] = static_cast<char>(u);
    return 2;
  }
  if (u >= 0x20 && u < 0x7f) {
    e[0] = static_cast<char>(u);
    return 1;
  }
  e[0] = '\\';
  e[1] = 'x';
  e[2] = kHex[u >> 4];
  e[3] = kHex[u & 0xf];
  return 4;
}

// Writes the escaped form through `put(const char*, n)`, at most `max_bytes` in all: whole
// when it fits, else as much as fits before the cut mark.
template <typename Put>
void escape(std::string_view in, std::size_t max_bytes, Put&& put, bool quotes = true) noexcept {
  char e[4];
  std::size_t total = 0;
  for (const char c : in) {
    total += escape_byte(static_cast<unsigned char>(c), e, quotes);
  }
  const std::size_t budget =
      total <= max_bytes ? max_bytes : (max_bytes >= kCut.size() ? max_bytes - kCut.size() : 0);
  std::size_t used = 0;
  for (const char c : in) {
    const std::size_t n = escape_byte(static_cast<unsigned char>(c), e, quotes);
    if (used + n > budget) {
      break;
    }
    put(e, n);
    used += n;
  }
  if (total > max_bytes && max_bytes >= kCut.size()) {
    put(kCut.data(), kCut.size());
  }
}

}  // namespace

std::string escaped(std::string_view untrusted, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(max_bytes, untrusted.size() + 8));
  escape(untrusted, max_bytes, [&](const char* p, std::size_t n) { out.append(p, n); });
  return out;
}

std::string printable(std::string_view untrusted, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(max_bytes, untrusted.size() + 8));
  escape(
      untrusted, max_bytes, [&](const char* p, std::size_t n) { out.append(p, n); }, false);
  return out;
}

const char* escape_into(std::string_view untrusted, char* out, std::size_t size) noexcept {
  if (size == 0) {
    return out;
  }
  std::size_t used = 0;
  escape(untrusted, size - 1, [&](const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      out[used++] = p[i];
    }
  });
  out[used] = '\0';
  return out;
}

bool is_plain(std::string_view s) noexcept {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f || u == '\\' || u == '"') {
      return false;
    }
  }
  return true;
}

bool is_escaped(std::string_view s) noexcept {
  const auto hex = [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (u < 0x20 || u >= 0x7f || u == '"') {
      return false;
    }
    if (u != '\\') {
      continue;
    }
    if (i + 1 < s.size() && (s[i + 1] == '\\' || s[i + 1] == '"')) {
      ++i;
    } else if (i + 3 < s.size() && s[i + 1] == 'x' && hex(s[i + 2]) && hex(s[i + 3])) {
      i += 3;
    } else {
      return false;
    }
  }
  return true;
}

}  // namespace ddmr::text
