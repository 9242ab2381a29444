#pragma once

// The one rule for printing text that came from outside the process: DDS samples (robot ids,
// event texts, participant and certificate names), the board (link errors and events), files
// and the command line echoed in errors. Whatever the bytes, the result is printable ASCII
// that a terminal cannot obey and that stays one field: bytes 0x20..0x7e are kept except
// '\' and '"', which are escaped ("\\", "\""), and every other byte is "\xHH". Too long an
// input is cut at a whole escape and marked with "...". Not real-time safe (the std::string
// form allocates); the buffer form allocates nothing.

#include <cstddef>
#include <string>
#include <string_view>

namespace ddmr::text {

/// The default cap on an escaped field: a line stays readable, a 4 KiB id stays a line.
inline constexpr std::size_t kEscapedMaxBytes = 256;

/// `untrusted` escaped, at most `max_bytes` long (the "..." mark included): for a field
/// between quotes (`text="..."`), which no byte of it can close.
[[nodiscard]] std::string escaped(std::string_view untrusted,
                                  std::size_t max_bytes = kEscapedMaxBytes);

/// The same rule but '"' kept as it is: for free text on a line of its own, where a quote
/// delimits nothing (`ddmr ctl`'s answer line). Still nothing a terminal would obey.
[[nodiscard]] std::string printable(std::string_view untrusted,
                                    std::size_t max_bytes = kEscapedMaxBytes);

/// The same into `out` (NUL-terminated, at most size - 1 characters). Returns `out`.
const char* escape_into(std::string_view untrusted, char* out, std::size_t size) noexcept;

/// Whether `s` is already printable as it is (escaped(s) == s): no byte needs escaping.
[[nodiscard]] bool is_plain(std::string_view s) noexcept;

/// Whether `s` is in escaped()'s output: printable ASCII in which '\' only starts "\\",
/// "\"" or "\xHH" (lower-case hex) and '"' only ends "\"". Printed as it is, it is as
/// safe as escaped() output (a quoted field stays one field): text escaped where it entered
/// is shown once, not escaped twice.
[[nodiscard]] bool is_escaped(std::string_view s) noexcept;

}  // namespace ddmr::text
