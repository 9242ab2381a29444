#pragma once

// The files of the web view (lib/web/assets/), built into the binary: the robot's network
// may be offline, so the page loads nothing from elsewhere.

#include <span>
#include <string_view>

namespace ddmr::web {

struct Asset {
  std::string_view path;          ///< as requested: "/", "/monitor.js", ...
  std::string_view content_type;  ///< "text/html; charset=utf-8", ...
  std::string_view body;
};

/// The page's files, embedded at build time from lib/web/assets/ (lib/web/embed_assets.cmake
/// writes them into a source file in the build tree).
[[nodiscard]] std::span<const Asset> monitor_assets() noexcept;

}  // namespace ddmr::web
