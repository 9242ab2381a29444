#include "ddmr/config/tuned_config_writer.hpp"

#include <yaml-cpp/yaml.h>

#include <sstream>

#include "ddmr/config/config_error.hpp"

namespace ddmr::config {
namespace {

/// node[a][b]...[z] = value for the dotted path "a.b...z" (any depth: each descriptor's
/// parameters decide theirs).
void set_at(YAML::Node node, const std::string& path, double value) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) {
    node[path] = value;
  } else {
    set_at(node[path.substr(0, dot)], path.substr(dot + 1), value);
  }
}

}  // namespace

std::string tuned_config_yaml(const std::string& source_path, const std::string& kind,
                              const std::vector<std::pair<std::string, double>>& values,
                              const std::string& plant_kind, double rate_hz,
                              const std::string& header) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(source_path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_path + ": " + e.msg);
  }
  root["controller"]["kind"] = kind;
  YAML::Node section = root["controller"][kind];
  for (const auto& [key, value] : values) {
    set_at(section, key, value);
  }
  root["plant"]["kind"] = plant_kind;
  root["control_rate_hz"] = rate_hz;
  YAML::Emitter out;
  out.SetDoublePrecision(6);
  out << root;
  std::ostringstream text;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) {
    text << "# " << line << '\n';
  }
  text << out.c_str() << '\n';
  return text.str();
}

}  // namespace ddmr::config
