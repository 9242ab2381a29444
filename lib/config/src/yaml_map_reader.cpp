#include "yaml_map_reader.hpp"

#include <cmath>
#include <sstream>

namespace ddmr::config {

std::string echoed(const std::string& value, std::size_t max_bytes) {
  return value.size() <= max_bytes ? value : value.substr(0, max_bytes) + "...";
}

std::string located(const std::string& file, const YAML::Node& at, const std::string& key,
                    const std::string& why) {
  std::ostringstream out;
  out << file;
  if (at.IsDefined() && at.Mark().line >= 0) {
    out << ':' << at.Mark().line + 1 << ':' << at.Mark().column + 1;
  }
  out << ": " << (key.empty() ? std::string("(top level)") : echoed(key, 128)) << ": " << why;
  return out.str();
}

YamlMapReader::YamlMapReader(const YAML::Node& node, std::string path, const std::string& file,
                             bool optional_section)
    : node_(node), path_(std::move(path)), file_(file) {
  if (!node_.IsDefined() || node_.IsNull()) {
    if (!optional_section) {
      fail_here("missing section");
    }
    node_ = YAML::Node(YAML::NodeType::Map);
    return;
  }
  if (!node_.IsMap()) {
    fail_here("expected a mapping of keys to values");
  }
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {
      fail(it->first, path_, "keys must be plain names");
    }
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) {
      fail(it->first, key_path(key), "duplicate key");
    }
  }
}

std::string YamlMapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMapReader::fail(const YAML::Node& at, const std::string& key,
                         const std::string& why) const {
  throw ConfigError(located(file_, at, key, why));
}

void YamlMapReader::fail_here(const std::string& why) const {
  fail(node_, path_, why);
}

bool YamlMapReader::has(const std::string& key) const {
  return node_[key].IsDefined();
}

YAML::Node YamlMapReader::node(const std::string& key, bool optional) {
  read_.insert(key);
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  if (!n.IsDefined()) {
    if (!optional) {
      fail(node_, key_path(key), "missing required key");
    }
    return n;  // undefined: IsDefined() is false
  }
  return n;
}

double YamlMapReader::number(const std::string& key, std::optional<double> fallback, Range range) {
  const YAML::Node n = node(key, fallback.has_value());
  if (!n.IsDefined()) {
    return *fallback;
  }
  double value = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, value) || !std::isfinite(value)) {
    fail(n, key_path(key),
         "expected a finite number, got '" +
             (n.IsScalar() ? echoed(n.Scalar())
                           : std::string("a ") + (n.IsMap() ? "mapping" : "sequence")) +
             "'");
  }
  const bool below = range.min_exclusive ? value <= range.min : value < range.min;
  if (below || value > range.max) {
    std::ostringstream why;
    why << "value " << value << " is out of range ";
    why << (range.min_exclusive ? "(" : "[") << range.min << ", " << range.max << "]";
    fail(n, key_path(key), why.str());
  }
  return value;
}

long long YamlMapReader::integer(const std::string& key, std::optional<long long> fallback,
                                 long long min, long long max) {
  const YAML::Node n = node(key, fallback.has_value());
  if (!n.IsDefined()) {
    return *fallback;
  }
  long long value = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, value)) {
    fail(n, key_path(key),
         "expected an integer, got '" +
             (n.IsScalar() ? echoed(n.Scalar()) : std::string("a collection")) + "'");
  }
  if (value < min || value > max) {
    fail(n, key_path(key),
         "value " + std::to_string(value) + " is out of range [" + std::to_string(min) + ", " +
             std::to_string(max) + "]");
  }
  return value;
}

std::string YamlMapReader::choice(const std::string& key, std::optional<std::string> fallback,
                                  const std::vector<std::string>& allowed) {
  const YAML::Node n = node(key, fallback.has_value());
  if (!n.IsDefined()) {
    return *fallback;
  }
  std::string known;
  for (const auto& a : allowed) {
    known += (known.empty() ? "" : ", ") + a;
  }
  if (!n.IsScalar()) {
    fail(n, key_path(key), "expected one of: " + known);
  }
  for (const auto& a : allowed) {
    if (n.Scalar() == a) {
      return a;
    }
  }
  std::string why = "'";  // appended, not "'" + ...: GCC 12's -Wrestrict false positive
  why += echoed(n.Scalar());
  why += "' is not one of: " + known;
  fail(n, key_path(key), why);
}

YamlMapReader YamlMapReader::map(const std::string& key, bool optional) {
  const YAML::Node n = node(key, true);
  if (!n.IsDefined() || n.IsNull()) {
    if (!optional) {
      fail(node_, key_path(key), "missing section");
    }
    return YamlMapReader(YAML::Node(), key_path(key), file_, true);
  }
  return YamlMapReader(n, key_path(key), file_, optional);
}

void YamlMapReader::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (read_.count(key) == 0) {
      fail(it->first, key_path(key), "unknown key");
    }
  }
}

}  // namespace ddmr::config
