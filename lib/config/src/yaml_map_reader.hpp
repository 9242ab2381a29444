#pragma once

// Strict reading of one YAML mapping: every key read is ticked off, finish() rejects the
// rest, and duplicate keys are caught on construction. Private to the config library.

#include <yaml-cpp/yaml.h>

#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ddmr/config/config_error.hpp"

namespace ddmr::config {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
};

inline constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true};
inline constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false};

class YamlMapReader {
 public:
  /// `node` must be a mapping (or null/absent, read as empty when `optional_section`).
  YamlMapReader(const YAML::Node& node, std::string path, const std::string& file,
                bool optional_section = false);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] double number(const std::string& key, std::optional<double> fallback,
                              Range range = {});
  [[nodiscard]] long long integer(const std::string& key, std::optional<long long> fallback,
                                  long long min, long long max);
  [[nodiscard]] std::string choice(const std::string& key, std::optional<std::string> fallback,
                                   const std::vector<std::string>& allowed);
  /// A sub-mapping; absent gives an empty reader when optional.
  [[nodiscard]] YamlMapReader map(const std::string& key, bool optional);
  /// The raw node for a key (ticked off), or a null node.
  [[nodiscard]] YAML::Node node(const std::string& key, bool optional);

  /// Rejects keys that were never read.
  void finish() const;

  [[nodiscard]] std::string key_path(const std::string& key) const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& why) const;
  [[noreturn]] void fail_here(const std::string& why) const;
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  YAML::Node node_;
  std::string path_;
  std::string file_;
  std::set<std::string> read_;
};

/// "FILE:LINE:COL: KEY: why", from a node's mark; KEY cut as echoed() cuts, at 128 bytes.
[[nodiscard]] std::string located(const std::string& file, const YAML::Node& at,
                                  const std::string& key, const std::string& why);

/// A value of the file as an error echoes it: its first `max_bytes` bytes, then "..." if it
/// was longer, so that the reason after it stays on the line. Not escaped: what() is
/// escaped where it is printed (config_error.hpp).
[[nodiscard]] std::string echoed(const std::string& value, std::size_t max_bytes = 64);

}  // namespace ddmr::config
